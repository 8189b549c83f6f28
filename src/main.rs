//! The `nepso` command line. STUB: the experiment work replaces this file.
fn main() {}
