//! Parameter files (TOML and CSV), the gait files' full precision, and the
//! trajectory / picture outputs.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)
use nepso::biped::{BipedConfig, BipedProblem, Trajectory};
use nepso::cpg::{ParamSpace, Tau1Range};
use nepso::experiment::param_file::{parse_config, read_params, to_vector};
use std::path::Path;

fn gait(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios/gaits")
        .join(name)
}

#[test]
fn toml_and_csv_parameter_files_agree() {
    let f = read_params(&gait("walker-es-seed3.toml")).unwrap();
    let cfg = f.config.clone().unwrap();
    assert_eq!(cfg.tau1_range, Tau1Range::Narrow);
    let space = ParamSpace::new(cfg.tau1_range);
    let x = to_vector(&space, &f.named).unwrap();
    let dir = tempfile::tempdir().unwrap();
    // Wide CSV (header + row) and long CSV (name,value rows), full precision.
    let wide = dir.path().join("wide.csv");
    let names = space.names();
    let vals: Vec<String> = x.iter().map(|v| format!("{v:?}")).collect();
    std::fs::write(&wide, format!("{}\n{}\n", names.join(","), vals.join(","))).unwrap();
    let long = dir.path().join("long.csv");
    let rows: Vec<String> = names
        .iter()
        .zip(&vals)
        .map(|(n, v)| format!("{n},{v}"))
        .collect();
    std::fs::write(&long, format!("name,value\n{}\n", rows.join("\n"))).unwrap();
    for p in [wide, long] {
        let g = read_params(&p).unwrap();
        assert!(g.config.is_none());
        let y = to_vector(&space, &g.named).unwrap();
        assert_eq!(
            x.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            y.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
    }
}

#[test]
fn bad_parameter_files_are_refused() {
    let space = ParamSpace::new(Tau1Range::Paper);
    let mut named: Vec<(String, f64)> = space.names().into_iter().map(|n| (n, 0.0)).collect();
    named.pop();
    assert!(to_vector(&space, &named)
        .unwrap_err()
        .to_string()
        .contains("missing"));
    // A NaN or an infinity is there but not finite: never "missing".
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut all: Vec<(String, f64)> = space.names().into_iter().map(|n| (n, 0.0)).collect();
        all[3].1 = bad;
        let e = to_vector(&space, &all).unwrap_err().to_string();
        assert!(e.contains(&format!("parameter `{}` is", all[3].0)), "{e}");
        assert!(e.contains("not finite") && !e.contains("missing"), "{e}");
    }
    named.push(("gamma_ankle2".into(), 0.5));
    named.push(("nonsense".into(), 0.5));
    assert!(to_vector(&space, &named)
        .unwrap_err()
        .to_string()
        .contains("unknown parameter"));
    assert!(parse_config("[biped]\nno_such_field = 1\n").is_err());
    assert_eq!(parse_config("[biped]\n").unwrap(), BipedConfig::default());
    assert_eq!(parse_config("").unwrap(), BipedConfig::default());
    assert!(BipedProblem::new(parse_config("[sim]\ndt = -1.0\n").unwrap()).is_err());
    assert!(BipedProblem::new(
        parse_config("[sim]\nstepper = \"quick\"\nquick_iterations = 20\n").unwrap()
    )
    .is_err());
}

#[test]
fn write_gait_writes_trajectory_and_pictures() {
    let f = read_params(&gait("walker-es-seed3.toml")).unwrap();
    let mut cfg = f.config.unwrap();
    cfg.sim.t_pre = 1.0;
    let p = BipedProblem::new(cfg).unwrap();
    let x = to_vector(p.space(), &f.named).unwrap();
    let dir = tempfile::tempdir().unwrap();
    nepso::experiment::gaits::write_gait(&p, &x, dir.path(), "w").unwrap();
    let csv = dir.path().join("w-trajectory.csv");
    let t = Trajectory::read_csv(std::fs::File::open(&csv).unwrap()).unwrap();
    // 1001 rows (t = 0 and 1000 steps) kept every 10th, plus the last.
    assert_eq!(t.rows.len(), 101);
    assert!((t.rows.last().unwrap().time - 1.0).abs() < 1e-12);
    for ext in ["svg", "png"] {
        let m = std::fs::metadata(dir.path().join(format!("w-gait.{ext}"))).unwrap();
        assert!(m.len() > 1000);
    }
}
