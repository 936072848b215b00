//! Link options of the FMU binary (the `cdylib`).
//!
//! `-z nodelete` (Linux): the shared library stays mapped after the importer's `dlclose`. The
//! bundled static HDF5 2.x keeps its per-thread state under a `pthread_key_create` key whose
//! destructor is a function of this library, and hdf5-metno turns off HDF5's `atexit` clean-up
//! (`H5dont_atexit`), so nothing deletes the key at unload: a thread that called into the FMU
//! and exits after the FMU was unloaded would jump into unmapped code (SIGSEGV in
//! `__nptl_deallocate_tsd`, seen in the host's FMU-coupling tests). Kept mapped, the destructor
//! stays valid; an importer that loads the same file again gets the same copy back.
fn main() {
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");
    }
    println!("cargo:rerun-if-changed=build.rs");
}
