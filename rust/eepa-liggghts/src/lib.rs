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

extern "C" {
    /// The shim's attach hook (liggghts/src/eepa_rolling_pass.cpp), hidden in the C++ objects.
    fn eepa_shim_attach(lmp: *mut std::ffi::c_void);
}

/// Called by `liggghts-eepa` with the LAMMPS instance before it reads the deck: adds the
/// plugin's fix style (`eepa/rolling/implicit`). Exported from the plugin (the C++ symbols
/// are all hidden).
///
/// # Safety
/// `lmp` is a live `LAMMPS_NS::LAMMPS *`.
#[no_mangle]
pub unsafe extern "C" fn eepa_liggghts_attach(lmp: *mut std::ffi::c_void) {
    // SAFETY: the caller's contract; the shim only registers a style in its fix map.
    unsafe { eepa_shim_attach(lmp) }
}
