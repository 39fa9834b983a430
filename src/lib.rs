#![doc = include_str!("../README.md")]

pub use txtmp_core::*;
