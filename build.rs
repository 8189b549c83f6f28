//! Compile the C reference programs in `csrc/*.c` (every file, so others
//! can add scenes) into one static archive that is linked into tests and
//! benches only, never into the library or the binary.

fn main() {
    // Without the robot floor there is no ODE to link the references to.
    #[cfg(feature = "biped")]
    biped();
}

#[cfg(feature = "biped")]
fn biped() {
    use std::env;
    use std::path::PathBuf;
    println!("cargo:rerun-if-changed=csrc");
    println!("cargo:rerun-if-changed=build.rs");
    let ode = pkg_config::Config::new()
        .cargo_metadata(false)
        .probe("ode")
        .unwrap_or_else(|e| {
            panic!(
                "nepso: pkg-config could not find ODE ({e}); install it with: \
                 sudo apt-get install -y libode-dev pkg-config"
            )
        });
    let mut files: Vec<PathBuf> = std::fs::read_dir("csrc")
        .expect("csrc/ exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "c"))
        .collect();
    files.sort();
    if files.is_empty() {
        return;
    }
    // Same precision as ode-sys (it exports `precision` through `links`).
    let precision = env::var("DEP_ODE_PRECISION").unwrap_or_else(|_| "dDOUBLE".into());
    let mut build = cc::Build::new();
    build
        .files(&files)
        .include("csrc")
        .define(&precision, None)
        // No fused multiply-add: C must round like Rust does.
        .flag_if_supported("-ffp-contract=off")
        .warnings(true)
        .cargo_metadata(false);
    for p in &ode.include_paths {
        build.include(p);
    }
    build.compile("nepso_csrc");
    let out = PathBuf::from(env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    let archive = out.join("libnepso_csrc.a");
    for kind in ["tests", "benches"] {
        println!("cargo:rustc-link-arg-{kind}={}", archive.display());
        for l in &ode.libs {
            println!("cargo:rustc-link-arg-{kind}=-l{l}");
        }
        println!("cargo:rustc-link-arg-{kind}=-lstdc++");
        println!("cargo:rustc-link-arg-{kind}=-lm");
    }
}
