//! # eepa-dem
//!
//! A DEM mini-solver that runs LIGGGHTS 3.8 granular decks (`eepa-dem -in DECK`) with the
//! project's contact law and LIGGGHTS' own native models, and writes what LIGGGHTS would.
//!
//! Module map, in the order data flows (see DESIGN.md):
//! - the deck front end is the `eepa-deck` crate; [`engine`] is its host: the command table,
//!   one row per deck command, and what formulas see of the engine;
//! - [`scene`]: particles, regions, properties, contact-model resolution, walls, meshes, fixes;
//! - [`step`]: one time step — neighbour list, contact history, forces, integration;
//! - [`output`]: thermo, computes, dumps, the screen and log streams;
//! - [`cli`]: the `eepa-dem` command line (a library function, so that eepa-validate can run
//!   the mini-solver from its own executable).

#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::too_many_arguments, clippy::needless_range_loop)]

pub mod cli;
pub mod engine;
pub mod output;
pub mod scene;
pub mod signal;
pub mod state;
pub mod step;

pub use engine::Engine;
