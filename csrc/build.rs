//! With the `ode` feature: compile the C reference programs `*.c` of this
//! folder (every file, so others can add scenes) into one static archive,
//! bundled into this crate, against the system ODE (pkg-config) with
//! ode-sys's precision. Without it: nothing.

fn main() {
    #[cfg(feature = "ode")]
    compile();
}

#[cfg(feature = "ode")]
fn compile() {
    use std::env;
    use std::path::PathBuf;
    let dir = PathBuf::from(env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let ode = pkg_config::Config::new()
        // ode-sys links libode; this only needs the include paths.
        .cargo_metadata(false)
        .probe("ode")
        .unwrap_or_else(|e| {
            panic!(
                "nepso-csrc: pkg-config could not find ODE ({e}); install it with: \
                 sudo apt-get install -y libode-dev pkg-config"
            )
        });
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("the crate's folder reads")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "c"))
        .collect();
    files.sort();
    // The whole folder: the C files, the header, a new file, this script.
    println!("cargo:rerun-if-changed={}", dir.display());
    // Same precision as ode-sys (it exports `precision` through `links`).
    let precision = env::var("DEP_ODE_PRECISION").unwrap_or_else(|_| "dDOUBLE".into());
    let mut build = cc::Build::new();
    build
        .files(&files)
        .include(&dir)
        .define(&precision, None)
        // No fused multiply-add: C must round like Rust does.
        .flag_if_supported("-ffp-contract=off")
        .warnings(true);
    for p in &ode.include_paths {
        build.include(p);
    }
    // Links the archive into this crate (cargo:rustc-link-lib=static=...),
    // and so into the tests and benches that use it, before ode-sys's libode.
    build.compile("nepso_ref");
}
