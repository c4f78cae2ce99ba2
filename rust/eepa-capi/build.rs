//! Generates the Rust declarations of the C ABI from the hand-written header, so that the
//! header (the contract) and the Rust implementation cannot drift: lib.rs checks every
//! exported function against the generated declaration at compile time.

use std::env;
use std::path::PathBuf;

fn main() {
    let header = PathBuf::from(env::var("CARGO_MANIFEST_DIR").unwrap()).join("../../liggghts/include/eepa.h");
    println!("cargo:rerun-if-changed={}", header.display());
    let bindings = bindgen::Builder::default()
        .header(header.to_string_lossy())
        .allowlist_function("eepa_.*")
        .allowlist_type("eepa_.*")
        .allowlist_var("EEPA_.*")
        .default_enum_style(bindgen::EnumVariation::Consts)
        .derive_default(true)
        .derive_debug(true)
        .layout_tests(true)
        .generate()
        .unwrap_or_else(|e| {
            panic!(
                "bindgen could not read {}: {e}\n\
                 bindgen needs libclang: apt-get install -y --no-install-recommends libclang-dev clang",
                header.display()
            )
        });
    let out = PathBuf::from(env::var("OUT_DIR").unwrap()).join("eepa_bindings.rs");
    bindings.write_to_file(&out).expect("write bindings");
}
