//! The command-line interface's subcommands (the binary `nepso` parses the
//! arguments and dispatches here).

pub mod evaluate;
