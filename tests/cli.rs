//! snapcap as a user meets it: the commands' exit codes, messages and outputs, sweeps,
//! merges and reports, the JSON contract, and the case key audit. One test binary, one
//! module per category.

#[path = "common/mod.rs"]
mod common;

#[path = "cli/campaign.rs"]
mod campaign;
#[path = "cli/case_keys.rs"]
mod case_keys;
#[path = "cli/commands.rs"]
mod commands;
#[path = "cli/hostile.rs"]
mod hostile;
#[path = "cli/json_keys.rs"]
mod json_keys;
#[path = "cli/limits.rs"]
mod limits;
#[path = "cli/render.rs"]
mod render;
#[path = "cli/sweeps.rs"]
mod sweeps;
