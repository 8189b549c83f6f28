//! STUB benchmark, to be written.
fn main() {}
