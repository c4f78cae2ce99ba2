//! The eepa LIGGGHTS plugin: `libeepa_liggghts.so`.
//!
//! The C++ shim in `liggghts/src/` (normal model `eepa`, rolling model `edem`, and the
//! registration of every `pair_style gran` / `fix wall/gran` combination that names them) is
//! compiled by `build.rs` and linked here, whole, together with the Rust law behind the C ABI
//! of `liggghts/include/eepa.h` (crate `eepa-capi`). Loading the library registers the styles
//! with LIGGGHTS; nothing needs to be called. Every symbol but the C ABI is hidden, so the
//! LIGGGHTS template instances compiled into the shim never replace the library's own.

// Links the law's C ABI, which the shim calls.
extern crate eepa_capi;
