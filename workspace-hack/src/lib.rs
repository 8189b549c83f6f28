//! No code. This crate only asks for features of shared dependencies, so
//! that the builds of `make test` resolve them alike (see its Cargo.toml).
#![no_std]
