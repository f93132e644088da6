//! How many runs advance together: the lane widths and the rule that picks one for the
//! core's L2 cache.

/// How many runs [`Simulation::run_batch`](super::Simulation::run_batch) advances together.
pub const LANES: usize = 8;

/// The lane widths [`Simulation::run_stream`](super::Simulation::run_stream) offers.
pub const LANE_WIDTHS: [usize; 5] = [1, 2, 4, 8, 16];

/// The bytes of a lane's state per row of the structure: `q`, `ŝ`, `p̂` and the increment,
/// one `f64` each.
pub const LANE_BYTES_PER_ROW: usize = 32;

/// The lane width for a structure of `dofs` rows on a core with `l2_bytes` of L2 cache:
/// 8 when the lanes' state (`LANE_BYTES_PER_ROW · dofs · width`) of 8 stays within
/// [`LANE_CACHE_FACTOR`] times the cache, else 4, else 2. Measured on the paper's mesh
/// (8,404 rows; the state of 8 lanes is 2.2 MB, `docs/datasets.md`): on a core with 1 MB
/// of L2, 32 runs at 300 km/h on two threads, 4 lanes 161 G cycles, 8 lanes 130 G,
/// 16 lanes 144 G; on a core with 512 KB, `panhead dataset bench --runs 16`, 8 lanes
/// project the paper's datasets to 73 and 79 minutes against 90 and 95 for 4 lanes (two
/// interleaved pairs): the passes stream the state through the shared L3 either way.
/// Wider than 8 is never chosen: sixteen lanes spill the 16 AVX2 registers that the
/// triangular passes keep their latest rows in, whatever the cache.
pub fn lane_width_for_cache(dofs: usize, l2_bytes: usize) -> usize {
    [8, 4]
        .into_iter()
        .find(|w| (LANE_BYTES_PER_ROW * dofs * w) as f64 <= LANE_CACHE_FACTOR * l2_bytes as f64)
        .unwrap_or(2)
}

/// This machine's L2 cache per core (bytes), from Linux's
/// `/sys/devices/system/cpu/cpu0/cache`; `None` where that cannot be read.
pub fn l2_cache_bytes() -> Option<usize> {
    let dir = std::path::Path::new("/sys/devices/system/cpu/cpu0/cache");
    std::fs::read_dir(dir).ok()?.flatten().find_map(|e| {
        let read = |f: &str| std::fs::read_to_string(e.path().join(f)).ok();
        (read("level")?.trim() == "2").then_some(())?;
        let size = read("size")?;
        let size = size.trim();
        let (digits, unit) = size.split_at(size.find(|c: char| !c.is_ascii_digit())?);
        let k: usize = digits.parse().ok()?;
        match unit {
            "K" => Some(k << 10),
            "M" => Some(k << 20),
            _ => None,
        }
    })
}

/// How many times the L2 the state of the chosen lanes may span (see
/// [`lane_width_for_cache`]): 8 lanes of the paper's mesh are chosen down to an L2 of
/// about 430 KB.
pub const LANE_CACHE_FACTOR: f64 = 5.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_mesh_takes_eight_lanes_on_both_kinds_of_core() {
        let dofs = 8_404;
        assert_eq!(lane_width_for_cache(dofs, 1 << 20), 8);
        assert_eq!(lane_width_for_cache(dofs, 512 << 10), 8);
        assert_eq!(lane_width_for_cache(dofs, 256 << 10), 4);
        assert_eq!(lane_width_for_cache(dofs, 64 << 10), 2);
    }
}
