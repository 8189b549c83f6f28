//! Scenario files, seeded runs, checkpoints, CSV outputs, sharding, merging.
//! STUB: the experiment work replaces this file.
