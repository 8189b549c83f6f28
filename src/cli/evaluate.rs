//! `nepso evaluate` and `nepso render`.
//! STUB: the biped work replaces this file; the names are the contract.

use std::path::PathBuf;

/// Arguments of `nepso evaluate`.
#[derive(Debug, clap::Args)]
pub struct EvaluateArgs {
    /// A parameter file (TOML or CSV of named parameters).
    pub params: PathBuf,
}

/// Arguments of `nepso render`.
#[derive(Debug, clap::Args)]
pub struct RenderArgs {
    /// A trajectory CSV written by `nepso evaluate --trajectory`.
    pub trajectory: PathBuf,
}

/// Run `nepso evaluate`.
pub fn evaluate(_args: &EvaluateArgs) -> anyhow::Result<()> {
    anyhow::bail!("not implemented yet")
}

/// Run `nepso render`.
pub fn render(_args: &RenderArgs) -> anyhow::Result<()> {
    anyhow::bail!("not implemented yet")
}
