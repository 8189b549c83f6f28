//! Nothing to build: the script exists so that `[build-dependencies]`
//! (syn's features on the host side) are part of the graph.
fn main() {}
