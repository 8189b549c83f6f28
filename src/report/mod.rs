//! `nepso report`: Markdown tables from results folders, for the
//! interpretation study of the numerical experiments (Tables 6–9).
//!
//! Every number printed comes from a folder's `summary.csv` (written by
//! `nepso run`); the folder's `scenario.toml` gives its name, description,
//! test function and the `[interpretation]` fields it sets. Nothing is typed
//! by hand: the study page pastes this output.
//!
//! * `load`: reading a folder;
//! * `format`: 4-significant-digit numbers and ranks with ties;
//! * `markdown`: the per-folder tables and the cross-tables;
//! * [`sweep`]: the tables of a `nepso sweep` folder (`--sweep`);

pub mod adoption;
pub(crate) mod format;
pub(crate) mod load;
pub(crate) mod markdown;
pub mod page;
pub mod reproduce;
pub mod sweep;
pub mod table11;
pub mod verdicts;
pub mod walks;

pub use load::{load_folder, FolderResult, MethodRow};
pub use markdown::{render, ReportOptions};
