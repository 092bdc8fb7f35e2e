//! One module per command: its flags (clap) and its `run`.

pub mod analyze_demo;
pub mod demo;
pub mod enumerate;
pub mod experiment;
pub mod experiment_binding;
pub mod run;
pub mod scenarios;
pub mod settle;
pub mod sim;
pub mod slice;
pub mod trials;
pub mod two_box;
pub mod validate;
