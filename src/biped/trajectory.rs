//! The recorded trajectory of an episode and its CSV form.

use super::model::{body, Robot};
use crate::cpg::JOINTS;
use std::io::{Read, Write};

/// One recorded instant.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryRow {
    /// Simulated time (s).
    pub time: f64,
    /// Waist centre.
    pub torso: [f64; 3],
    /// Left foot (sole centre).
    pub left_foot: [f64; 3],
    /// Right foot (sole centre).
    pub right_foot: [f64; 3],
    /// Joint anchors: l hip, l knee, l ankle, r hip, r knee, r ankle.
    pub anchors: [[f64; 3]; 6],
    /// The ten DOF angles (rad), [`JOINTS`] order.
    pub angles: [f64; 10],
    /// The ten CPG targets (rad).
    pub targets: [f64; 10],
    /// Contact joints created in the last step.
    pub contacts: usize,
}

impl TrajectoryRow {
    /// Read the robot's state.
    pub fn capture(
        r: &Robot,
        time: f64,
        angles: [f64; 10],
        targets: [f64; 10],
        contacts: usize,
    ) -> Self {
        let mut anchors = [[0.0; 3]; 6];
        for (j, a) in anchors.iter_mut().enumerate() {
            *a = r.anchor(j);
        }
        TrajectoryRow {
            time,
            torso: r.world.position(r.bodies[body::WAIST]),
            left_foot: r.world.position(r.bodies[body::L_FOOT]),
            right_foot: r.world.position(r.bodies[body::R_FOOT]),
            anchors,
            angles,
            targets,
            contacts,
        }
    }
}

/// A recorded episode.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trajectory {
    /// Rows in time order.
    pub rows: Vec<TrajectoryRow>,
}

const ANCHOR_NAMES: [&str; 6] = ["l_hip", "l_knee", "l_ankle", "r_hip", "r_knee", "r_ankle"];

fn header() -> Vec<String> {
    let mut h = vec!["time".to_string()];
    for p in ["torso", "lfoot", "rfoot"].into_iter().chain(ANCHOR_NAMES) {
        for a in ["x", "y", "z"] {
            h.push(format!("{p}_{a}"));
        }
    }
    for j in JOINTS {
        h.push(format!("{j}_angle"));
    }
    for j in JOINTS {
        h.push(format!("{j}_target"));
    }
    h.push("contacts".into());
    h
}

impl Trajectory {
    /// Append a row.
    pub fn push(&mut self, r: TrajectoryRow) {
        self.rows.push(r);
    }

    /// Write as CSV (full round-trip precision), every `every`-th row plus
    /// the last.
    pub fn write_csv<W: Write>(&self, w: W, every: usize) -> anyhow::Result<()> {
        let mut out = csv::Writer::from_writer(w);
        out.write_record(header())?;
        let every = every.max(1);
        let n = self.rows.len();
        for (i, r) in self.rows.iter().enumerate() {
            if i % every != 0 && i + 1 != n {
                continue;
            }
            let mut rec = vec![format!("{:?}", r.time)];
            for p in [r.torso, r.left_foot, r.right_foot]
                .iter()
                .chain(r.anchors.iter())
            {
                rec.extend(p.iter().map(|v| format!("{v:?}")));
            }
            rec.extend(r.angles.iter().map(|v| format!("{v:?}")));
            rec.extend(r.targets.iter().map(|v| format!("{v:?}")));
            rec.push(r.contacts.to_string());
            out.write_record(rec)?;
        }
        out.flush()?;
        Ok(())
    }

    /// Read a CSV written by [`Trajectory::write_csv`].
    pub fn read_csv<R: Read>(r: R) -> anyhow::Result<Trajectory> {
        let mut rd = csv::Reader::from_reader(r);
        let expected = header();
        let got: Vec<String> = rd.headers()?.iter().map(str::to_string).collect();
        anyhow::ensure!(
            got == expected,
            "not a trajectory CSV (expected {} columns starting `time,torso_x`)",
            expected.len()
        );
        let mut t = Trajectory::default();
        for (line, rec) in rd.records().enumerate() {
            let rec = rec?;
            let v: Vec<f64> = rec
                .iter()
                .map(|s| s.parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|e| anyhow::anyhow!("row {}: {e}", line + 2))?;
            let p3 = |i: usize| [v[i], v[i + 1], v[i + 2]];
            let mut anchors = [[0.0; 3]; 6];
            for (j, a) in anchors.iter_mut().enumerate() {
                *a = p3(10 + 3 * j);
            }
            let mut angles = [0.0; 10];
            angles.copy_from_slice(&v[28..38]);
            let mut targets = [0.0; 10];
            targets.copy_from_slice(&v[38..48]);
            t.push(TrajectoryRow {
                time: v[0],
                torso: p3(1),
                left_foot: p3(4),
                right_foot: p3(7),
                anchors,
                angles,
                targets,
                contacts: v[48] as usize,
            });
        }
        Ok(t)
    }
}
