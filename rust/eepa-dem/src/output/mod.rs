//! What a run writes besides messages: thermo lines, computes, dumps, and C's printf
//! conversions they format with. It reads the scene and the step's contact state.

pub mod cformat;
pub mod compute;
pub mod dump;
pub mod thermo;
