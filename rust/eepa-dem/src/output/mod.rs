//! What a run writes besides messages: thermo lines, computes, dumps (numbers formatted with
//! C's printf conversions, `eepa_deck::format_*`). It reads the scene.

pub mod compute;
pub mod dump;
pub mod thermo;
