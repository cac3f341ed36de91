//! The scale benchmark's parts: a cohort, a timed command and a probe of the host's speed.
//!
//! A simulated cohort is written as a protocol, a command is timed with its peak memory, and the probe says
//! how fast the machine is at the time. `armbench-scale` (src/main.rs) puts them together; the end-to-end
//! smoke test runs a small one.

pub mod cohort;
pub mod measure;
pub mod probe;
