//! The command-line interface's subcommands (the binary `nepso` parses the
//! arguments and dispatches here).

pub mod cpg_study;
pub mod evaluate;
pub mod gaits;
pub mod inspect;
pub mod merge;
pub mod render;
pub mod report;
pub mod reproduce;
pub mod robustness;
pub mod run;
pub mod sweep;
