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
