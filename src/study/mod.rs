//! The interpretation studies, apart from the run pipeline of
//! [`crate::experiment`]: which reading of the paper's open points
//! reproduces which table, each with the score and the rule its protocol
//! wrote down before its runs (docs/study-*.md).
//!
//! * [`sweep`]: a base scenario expanded into many readings, run in memory
//!   (the test functions) or as folders (the biped), and scored: the
//!   numerical study's fit and claims ([`sweep::score`]), Table 11's and
//!   the walk's score ([`sweep::table11`]), the Tables 6–9 fit of a robot
//!   reading (`sweep::table69`), the NEPSO screen's stages
//!   (`sweep::nepso_stages`) and the adoption decision
//!   ([`sweep::adoption`]);
//! * [`cpg_study`]: the robot-readings study (random-vector eq. 28 rate,
//!   a short PSO, Table 12);
//! * [`walks`]: the walk score of plain run folders;
//! * [`robust_columns`]: the robustness columns of `best-params.csv`.

pub mod cpg_study;
pub mod robust_columns;
pub mod sweep;
pub mod walks;
