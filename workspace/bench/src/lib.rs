//! The scale benchmark's parts: a simulated cohort written as a protocol, a command timed with its peak
//! memory, and a probe of how fast the machine is at the time. `armbench-scale` (src/main.rs) puts them together; the end-to-end smoke test runs a small one.

pub mod cohort;
pub mod measure;
pub mod probe;
