//! # eepa-dem
//!
//! A DEM mini-solver that runs LIGGGHTS 3.8 granular decks (`eepa-dem -in DECK`) with the
//! project's contact law and LIGGGHTS' own native models, and writes what LIGGGHTS would.
//!
//! Module map, top to bottom: each layer imports only the layers below it (see DESIGN.md).
//! - [`cli`]: the `eepa-dem` command line (`main.rs` calls it; a library function, so that
//!   eepa-validate can run the mini-solver from its own executable);
//! - [`engine`]: the host of the deck front end (the `eepa-deck` crate): the command table,
//!   one row per deck command, the command parsers, runs, and what formulas see of the engine;
//! - [`output`]: thermo lines, computes, dumps (they read the scene);
//! - [`step`]: one time step — fixes, neighbour list, contact history, forces, walls,
//!   integration, energy ledger, checks;
//! - [`state`]: data and restart files;
//! - [`scene`]: plain data — box, regions, particles, properties, materials, walls, meshes;
//! - [`console`] (screen, log, progress line), [`codec`] (the bit-exact binary encoding of
//!   restart data) and [`signal`]: used by every layer.

#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::too_many_arguments, clippy::needless_range_loop)]

pub mod cli;
pub mod codec;
pub mod console;
pub mod engine;
pub mod output;
pub mod scene;
pub mod signal;
pub mod state;
pub mod step;

pub use engine::Engine;
