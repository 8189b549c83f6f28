//! Probe the system ODE with pkg-config, feed what it reports (include paths
//! and the floating-point precision) to bindgen, and compile the va_list shim.

use std::env;
use std::path::PathBuf;

const INSTALL_HINT: &str = "install the Debian packages with: \
sudo apt-get install -y libode-dev libclang-dev pkg-config \
(or run `make deps` in the nepso repository)";

fn main() {
    println!("cargo:rerun-if-changed=wrapper.h");
    println!("cargo:rerun-if-changed=shim.h");
    println!("cargo:rerun-if-changed=shim.c");
    println!("cargo:rerun-if-env-changed=PKG_CONFIG_PATH");

    let ode = match pkg_config::Config::new()
        .atleast_version("0.13")
        .probe("ode")
    {
        Ok(lib) => lib,
        Err(e) => panic!("ode-sys: pkg-config could not find ODE ({e}); {INSTALL_HINT}"),
    };

    // ode.pc carries the precision as a variable, not as a -D flag.
    let precision = pkg_config::get_variable("ode", "precision").unwrap_or_default();
    let precision_define = match precision.trim() {
        "dDOUBLE" | "" => "dDOUBLE",
        other => panic!(
            "ode-sys: this crate needs a double-precision ODE, but pkg-config reports \
             precision={other}; {INSTALL_HINT}"
        ),
    };
    println!("cargo:precision={precision_define}");

    let mut shim = cc::Build::new();
    shim.file("shim.c")
        .define(precision_define, None)
        .warnings(true);
    for p in &ode.include_paths {
        shim.include(p);
    }
    shim.compile("nepso_ode_shim");

    let mut builder = bindgen::Builder::default()
        .header("wrapper.h")
        .clang_arg(format!("-D{precision_define}"))
        .allowlist_function("d.*")
        .allowlist_type("d.*")
        .allowlist_var("d.*")
        .allowlist_function("nepso_ode_.*")
        .allowlist_type("nepso_ode_.*")
        .derive_default(true)
        .layout_tests(true)
        .parse_callbacks(Box::new(bindgen::CargoCallbacks::new()));
    for p in &ode.include_paths {
        builder = builder.clang_arg(format!("-I{}", p.display()));
    }
    let bindings = match builder.generate() {
        Ok(b) => b,
        Err(e) => panic!(
            "ode-sys: bindgen failed to generate the ODE bindings ({e}); \
             bindgen needs libclang: {INSTALL_HINT}"
        ),
    };
    let out = PathBuf::from(env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    bindings
        .write_to_file(out.join("bindings.rs"))
        .expect("ode-sys: could not write bindings.rs to OUT_DIR");
}
