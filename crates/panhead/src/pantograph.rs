//! `panhead pantograph`: the flexible-strip pantograph's rigid properties and modes.

use std::path::Path;

use panhead_pantograph::{FlexibleConfig, FlexiblePantograph, PantographSummary};

use crate::error::{read_text, CliError};
use crate::output::Out;

/// Prints the strip's mass, inertia, free–free modes and the coupled system's modes.
pub fn run(config: Option<&Path>, json: bool, out: &mut Out) -> Result<bool, CliError> {
    let config = match config {
        Some(p) => FlexibleConfig::from_toml_str(&read_text(p)?)?,
        None => FlexibleConfig::default(),
    };
    let summary = PantographSummary::new(&FlexiblePantograph::new(&config)?)?;
    out.report(json, &summary, &summary)?;
    Ok(true)
}
