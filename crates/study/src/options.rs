//! Options shared by the study's entry points.

use crate::error::StudyError;

/// Worker threads: `n`, or every core when `None`; 0 is refused (`--threads`).
pub fn threads(n: Option<usize>) -> Result<usize, StudyError> {
    match n {
        Some(0) => Err(StudyError::Usage("--threads must be at least 1".into())),
        Some(n) => Ok(n),
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get())),
    }
}

/// `--lanes`: one of the solver's lane widths, or `None` for the study's choice.
pub fn lanes(n: Option<usize>) -> Result<Option<usize>, StudyError> {
    match n {
        Some(w) if !panhead_interaction_solver::LANE_WIDTHS.contains(&w) => {
            Err(StudyError::Usage(format!(
                "--lanes {w}: must be one of {:?}",
                panhead_interaction_solver::LANE_WIDTHS
            )))
        }
        _ => Ok(n),
    }
}

/// `--scenario`: a preset (`sc1`, `sc2`, `sc3`) or a scenario file (TOML).
pub fn scenario(name: &str) -> Result<panhead_datasets::Scenario, StudyError> {
    if let Some(s) = panhead_datasets::Scenario::preset(name) {
        return Ok(s);
    }
    let path = std::path::Path::new(name);
    if !path.exists() {
        return Err(StudyError::Usage(format!(
            "--scenario {name:?}: neither sc1, sc2, sc3 nor an existing TOML file"
        )));
    }
    panhead_datasets::Scenario::from_toml_str(&crate::error::read_text(path)?).map_err(|e| {
        StudyError::Input {
            path: path.to_path_buf(),
            line: 0,
            message: e.to_string(),
        }
    })
}

/// `--shard I/N`, or from `SLURM_ARRAY_TASK_ID` / `SLURM_ARRAY_TASK_COUNT` when both are
/// set, or `None` (the whole dataset).
pub fn shard(arg: Option<&str>) -> Result<Option<panhead_datasets::Shard>, StudyError> {
    use panhead_datasets::Shard;
    if let Some(s) = arg {
        return Ok(Some(Shard::parse(s)?));
    }
    match (
        std::env::var("SLURM_ARRAY_TASK_ID"),
        std::env::var("SLURM_ARRAY_TASK_COUNT"),
    ) {
        (Ok(i), Ok(n)) => Ok(Some(Shard::parse(&format!("{i}/{n}"))?)),
        _ => Ok(None),
    }
}
