//! One simulation of a scenario, end to end: the installed line, the run, SAWP, windows,
//! `Rt_stag`, the Table 3 features, steady-arm detection matched to the true arms, and the
//! Table 4 rows with their labels.

use panhead_features::{
    detect_steady_arms, match_arms, table3, table4, table4_deviation_calibrated,
    table4_deviation_fixed, table4_deviation_names, table4_names, Extremum, SteadyArm,
    Table3Config,
};
use panhead_interaction_solver::{PantographRun, Run, RunOutput, SpeedProfile, StructureVariant};
use panhead_ocl_model::{StaggerConfig, StaggerGeometry};
use panhead_pantograph::FlexiblePantograph;
use serde::{Deserialize, Serialize};

use crate::error::DatasetError;
use crate::line::Line;
pub use crate::process::table3_names;
use crate::process::{Processor, RunWindows};
pub use crate::run_config::RunConfig;
use crate::scenario::SimulationDraw;
pub use crate::setup::{StudySetup, DEFAULT_SATURATION};
use crate::strip_mass::recorded_strip_mass;

/// A steady arm as installed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ArmTruth {
    /// Position (m).
    pub x_m: f64,
    /// Deviation of its lateral position from nominal (m).
    pub deviation_m: f64,
    /// Whether the deviation exceeds the scenario's threshold.
    pub faulty: bool,
}

/// A steady arm found on `Rt_stag`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Detection {
    /// Position (m).
    pub x_m: f64,
    /// `peak` or `notch`.
    pub kind: Extremum,
    /// The true arm it matches (index into the arms), if any.
    pub matched_arm: Option<usize>,
    /// Placed on the comb of the line's spans where `Rt_stag` showed no extremum
    /// (`detection_one_per_span`), rather than found; `false` in records made before.
    #[serde(default)]
    pub placed: bool,
}

/// What one simulation gives.
#[derive(Debug, Clone)]
pub struct SimulationResult {
    /// The steady arms inside the evaluated section.
    pub arms: Vec<ArmTruth>,
    /// The detections on the leading strip's `Rt_stag`.
    pub detected: Vec<Detection>,
    /// Table 3's features, in [`table3_names_of`] order (36, or 37 with the strip mass).
    pub table3: Vec<f64>,
    /// One Table 4 row per matched detection: (arm index, 8 features, faulty).
    pub table4: Vec<(usize, Vec<f64>, bool)>,
    /// The processed signals.
    pub windows: RunWindows,
    /// The raw run, when asked for.
    pub run: Option<RunOutput>,
    /// The lateral position of the wire along the line.
    pub stagger: StaggerGeometry,
    /// Wall time from the run's set-up to its last step (s); in a batch the lanes beside
    /// it share that time.
    pub solver_seconds: f64,
    /// Wall time of SAWP, windows, features and detection (s).
    pub processing_seconds: f64,
}

/// The name of Table 3's optional strip-mass column ([`StudySetup::table3_strip_mass`]).
pub const STRIP_MASS_COLUMN: &str = "strip_mass";

/// The Table 3 columns that `setup` makes: [`table3_names`], then [`STRIP_MASS_COLUMN`]
/// with [`StudySetup::table3_strip_mass`].
pub fn table3_names_of(setup: &StudySetup) -> Vec<String> {
    let mut names = table3_names();
    if setup.table3_strip_mass {
        names.push(STRIP_MASS_COLUMN.into());
    }
    names
}

/// Table 4's column names: the paper's 8, then the nominal-geometry extension
/// (`nominal_y_m`, `leading_rt_dev_m`, `trailing_rt_dev_m`; see
/// [`panhead_features::table4_deviation`]).
pub fn table4_feature_names() -> Vec<String> {
    let mut names = table4_names("leading", "trailing");
    names.extend(table4_deviation_names("leading", "trailing"));
    names
}

/// Table 3's 36 features of a run's or a recording's processed windows.
pub fn table3_of(windows: &RunWindows, setup: &StudySetup) -> Result<Vec<f64>, DatasetError> {
    let strips: Vec<_> = windows.strips.iter().map(|s| s.windows.clone()).collect();
    let (_, features) = table3(
        &strips,
        &Table3Config {
            extremum_prominence: setup.extremum_prominence,
            spacing: setup.processing.window.hop(),
        },
    )?;
    Ok(features)
}

/// The steady arms found on the leading strip's `Rt_stag` (paper §5.1.3), the comb of one
/// per span placed for a run at `speed_kmh` ([`StudySetup::detection_at`]).
pub fn detect_arms(
    windows: &RunWindows,
    setup: &StudySetup,
    speed_kmh: f64,
) -> Result<Vec<SteadyArm>, DatasetError> {
    Ok(detect_steady_arms(
        &windows.strips[0].rt,
        windows.centre[0],
        &setup.detection_at(windows, speed_kmh),
    )?)
}

/// Table 4's rows ([`table4_feature_names`]) at the arms `hits`, for a stagger of
/// amplitude `st_amp` and centre `st_ct` (m), each arm's nominal lateral position
/// `nominal` (m), and the reading of `Rt_stag` as a lateral position `saturation`
/// ([`panhead_features::table4_deviation`]), with a fitted offset when `offset`
/// ([`panhead_features::table4_deviation_calibrated`]), or, with `fixed`, one reading
/// per strip instead ([`panhead_features::table4_deviation_fixed`]).
#[allow(clippy::too_many_arguments)]
pub fn table4_rows(
    windows: &RunWindows,
    hits: &[SteadyArm],
    st_amp: f64,
    st_ct: f64,
    nominal: &[f64],
    saturation: Option<[f64; 2]>,
    offset: bool,
    fixed: Option<[[f64; 2]; 2]>,
) -> Result<Vec<Vec<f64>>, DatasetError> {
    let strips = [&windows.strips[0].windows, &windows.strips[1].windows];
    let mut rows = table4(strips, hits, st_amp, st_ct)?;
    // The deviation from nominal that each strip's Rt_stag indicates.
    let rt: [Vec<f64>; 2] = [0, 1].map(|s| rows.iter().map(|r| r[s]).collect());
    let deviations = match fixed {
        Some(calibration) => table4_deviation_fixed([&rt[0], &rt[1]], nominal, calibration),
        None => table4_deviation_calibrated([&rt[0], &rt[1]], nominal, saturation, offset),
    };
    for (row, extra) in rows.iter_mut().zip(deviations) {
        row.extend(extra);
    }
    Ok(rows)
}

/// Runs and processes one simulation of `draw` on `setup`'s line; `keep_run` keeps the
/// raw traces in the result. The same run, bit for bit, as the dataset that holds the
/// draw makes it ([`crate::batch::simulate_all`]).
pub fn simulate(
    setup: &StudySetup,
    draw: &SimulationDraw,
    faulty_threshold: f64,
    keep_run: bool,
) -> Result<SimulationResult, DatasetError> {
    simulate_on(
        &StudyLine::new(setup)?,
        setup,
        draw,
        faulty_threshold,
        keep_run,
    )
}

/// [`simulate`] the way it was done before runs shared a line: the line assembled and
/// solved with `draw`'s installation, its own factorization, one run alone. Kept as the
/// reference that the shared line is tested against (`tests/shared_line.rs`).
pub fn simulate_installed(
    setup: &StudySetup,
    draw: &SimulationDraw,
    faulty_threshold: f64,
    keep_run: bool,
) -> Result<SimulationResult, DatasetError> {
    let study = StudyLine {
        line: Line::with_installation(&setup.line, &draw.installation)?,
        panto: FlexiblePantograph::new(&setup.pantograph)?,
        nominal: false,
    };
    simulate_on(&study, setup, draw, faulty_threshold, keep_run)
}

/// One simulation of `draw` on `study`'s line, run alone and processed.
fn simulate_on(
    study: &StudyLine,
    setup: &StudySetup,
    draw: &SimulationDraw,
    faulty_threshold: f64,
    keep_run: bool,
) -> Result<SimulationResult, DatasetError> {
    let sim =
        panhead_interaction_solver::Simulation::new(study.line.catenary(), setup.integration)?;
    let models = typed_arena::Arena::new();
    let run = StudyRun::new(study, &models, setup, 0, draw.clone())?;
    let mut out = None;
    sim.run_stream(
        1,
        &mut std::iter::once(Ok::<_, DatasetError>(&run)),
        &mut |_, o| {
            out = Some(o);
            Ok(())
        },
    )?;
    let out = out.expect("one run");
    process(setup, &study.line, &run, out, faulty_threshold, keep_run)
}

/// The nominal line and the pantograph of a study, built once and shared by all its runs:
/// each run's installation enters as a [`StructureVariant`] on it.
pub struct StudyLine {
    line: Line,
    panto: FlexiblePantograph,
    /// Whether `line` is the nominal line (runs then carry their installation).
    nominal: bool,
}

impl StudyLine {
    /// Builds `setup`'s nominal line and pantograph.
    pub fn new(setup: &StudySetup) -> Result<Self, DatasetError> {
        Ok(Self {
            line: Line::new(&setup.line)?,
            panto: FlexiblePantograph::new(&setup.pantograph)?,
            nominal: true,
        })
    }

    /// The nominal line.
    pub fn line(&self) -> &Line {
        &self.line
    }
}

/// One simulation prepared for the solver: its draw, the wire's lateral geometry and
/// wear, its installation as a variant of the nominal line, the pantograph's run.
pub(crate) struct StudyRun<'p> {
    pub tag: usize,
    pub draw: SimulationDraw,
    pub stagger: StaggerGeometry,
    /// The installation on the nominal line; `None` when the line is built installed.
    variant: Option<StructureVariant>,
    pantographs: Vec<PantographRun<'p>>,
    duration: f64,
    pub started: std::time::Instant,
}

/// Where runs whose strips are not the setup's keep their own pantograph: one arena per
/// thread, freed when its runs are done.
pub(crate) type Pantographs = typed_arena::Arena<FlexiblePantograph>;

impl<'p> StudyRun<'p> {
    /// `draw` on `study`'s line, with the caller's `tag`; a run with its own strip mass
    /// builds its pantograph in `models`.
    pub fn new(
        study: &'p StudyLine,
        models: &'p Pantographs,
        setup: &StudySetup,
        tag: usize,
        draw: SimulationDraw,
    ) -> Result<Self, DatasetError> {
        let started = std::time::Instant::now();
        let line = &study.line;
        let c = &draw.conditions;
        let stagger = StaggerGeometry::new(
            &StaggerConfig {
                amplitude: c.st_amp,
                centre: c.st_ct,
                first_right: true,
            },
            line.supports(),
            &draw.installation.steady_arm_lateral_offsets,
            &c.disturbed,
        )?;
        let variant = study
            .nominal
            .then(|| StructureVariant::installation(line.catenary(), &draw.installation))
            .transpose()?;
        let lead = setup.pantograph.strip_spacing / 2.0;
        let speed = c
            .speed_profile
            .clone()
            .unwrap_or_else(|| SpeedProfile::constant(c.speed_kmh));
        let duration = line.duration_of(&speed.trajectory(line.run_start())?, lead);
        panhead_interaction_solver::check_run_steps(duration, setup.integration.dt)?;
        let model: &'p FlexiblePantograph =
            if c.strip_mass_factor == 1.0 && c.strip_asymmetry == 0.0 {
                &study.panto
            } else {
                let mut config = setup.pantograph.clone();
                config.strip.graphite.density *= c.strip_mass_factor;
                config.strip.carrier.density *= c.strip_mass_factor;
                config.strip.graphite_asymmetry += c.strip_asymmetry;
                models.alloc(FlexiblePantograph::new(&config)?)
            };
        let pantographs = vec![PantographRun {
            model,
            start: line.run_start(),
            speed,
        }];
        Ok(Self {
            tag,
            draw,
            stagger,
            variant,
            pantographs,
            duration,
            started,
        })
    }
}

impl Run for StudyRun<'_> {
    fn pantographs(&self) -> &[PantographRun<'_>] {
        &self.pantographs
    }
    fn lateral(&self, x: f64) -> f64 {
        self.stagger.lateral_at(x)
    }
    fn wear(&self, x: f64) -> f64 {
        self.draw.installation.wear.depth_at(x)
    }
    fn duration(&self) -> f64 {
        self.duration
    }
    fn variant(&self) -> Option<&StructureVariant> {
        self.variant.as_ref()
    }
}

/// The features of a finished run: SAWP, windows, `Rt_stag`, Table 3, steady-arm
/// detection matched to the true arms, Table 4.
pub(crate) fn process(
    setup: &StudySetup,
    line: &Line,
    run: &StudyRun<'_>,
    out: RunOutput,
    faulty_threshold: f64,
    keep_run: bool,
) -> Result<SimulationResult, DatasetError> {
    let solver_seconds = run.started.elapsed().as_secs_f64();
    let c = &run.draw.conditions;
    let stagger = &run.stagger;
    let t0 = std::time::Instant::now();
    let windows = Processor::new(setup.processing)?.process_recorded(
        &out,
        0,
        line.section(),
        &run.draw.sensors,
        c.seed,
    )?;
    let mut features = table3_of(&windows, setup)?;
    if setup.reads_strip_mass() {
        let recorder = (&run.draw.sensors, c.seed);
        let mass = recorded_strip_mass(setup, &out, c.speed_kmh, recorder, &windows)?;
        setup.scale_table3_by_mass(&mut features, mass.factor, c.speed_kmh)?;
        if setup.table3_strip_mass {
            features.push(mass.factor);
        }
    }
    let (from, to) = (windows.centre[0], windows.centre[windows.centre.len() - 1]);
    let supports: Vec<usize> = (1..line.supports().len() - 1)
        .filter(|&i| line.supports()[i] > from && line.supports()[i] < to)
        .collect();
    let arms: Vec<ArmTruth> = supports
        .iter()
        .map(|&i| ArmTruth {
            x_m: line.supports()[i],
            deviation_m: stagger.deviation(i),
            faulty: stagger.is_faulty(i, faulty_threshold),
        })
        .collect();
    let found = detect_arms(&windows, setup, c.speed_kmh)?;
    // Each detection takes the nearest unmatched arm within a quarter span, of any kind.
    let arms_x: Vec<f64> = arms.iter().map(|a| a.x_m).collect();
    let quarter = line.span() / 4.0;
    let mut detected = Vec::with_capacity(found.len());
    let mut matched = Vec::new();
    for (d, best) in found.iter().zip(match_arms(&found, &arms_x, None, quarter)) {
        if let Some(i) = best {
            matched.push((i, *d));
        }
        detected.push(Detection {
            x_m: d.position,
            kind: d.kind,
            matched_arm: best,
            placed: d.placed,
        });
    }
    let hits: Vec<_> = matched.iter().map(|(_, d)| *d).collect();
    // The nominal-geometry extension takes each arm's nominal lateral position.
    let nominal: Vec<f64> = matched
        .iter()
        .map(|(i, _)| stagger.nominal()[supports[*i]])
        .collect();
    let rows = table4_rows(
        &windows,
        &hits,
        c.st_amp,
        c.st_ct,
        &nominal,
        setup.deviation_saturation_m,
        setup.deviation_offset,
        setup.deviation_fixed(c.speed_kmh),
    )?;
    let table4 = matched
        .iter()
        .zip(rows)
        .map(|((i, _), row)| (*i, row, arms[*i].faulty))
        .collect();
    Ok(SimulationResult {
        arms,
        detected,
        table3: features,
        table4,
        windows,
        run: keep_run.then_some(out),
        stagger: stagger.clone(),
        solver_seconds,
        processing_seconds: t0.elapsed().as_secs_f64(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_with_its_own_strip_mass_gets_its_own_pantograph() {
        let mut scenario = crate::Scenario::preset("sc1").unwrap();
        scenario.setup.line.catenary.geometry.spans = 4;
        let counts = scenario.setup.counts().unwrap();
        // Off: every factor 1, records without the key.
        let plain = scenario.draw(3, 200.0, 0, counts).unwrap();
        assert_eq!(plain.conditions.strip_mass_factor, 1.0);
        assert!(!serde_json::to_string(&plain.conditions)
            .unwrap()
            .contains("strip_mass_factor"));
        scenario.strip_mass_scatter = 0.2;
        let factors: Vec<f64> = (0..200)
            .map(|k| {
                scenario
                    .draw(3, 200.0, k, counts)
                    .unwrap()
                    .conditions
                    .strip_mass_factor
            })
            .collect();
        assert!(factors.iter().all(|f| (0.8..=1.2).contains(f)));
        let mean = factors.iter().sum::<f64>() / 200.0;
        assert!((mean - 1.0).abs() < 0.02, "{mean}");
        // The scatter leaves the other draws alone.
        let scattered = scenario.draw(3, 200.0, 0, counts).unwrap();
        assert_eq!(scattered.installation, plain.installation);
        assert_eq!(scattered.conditions.st_amp, plain.conditions.st_amp);
        // Its strips weigh the factor times the nominal strips; the shared model stays.
        let study = StudyLine::new(&scenario.setup).unwrap();
        let models = Pantographs::new();
        let run = StudyRun::new(&study, &models, &scenario.setup, 0, scattered.clone()).unwrap();
        let f = scattered.conditions.strip_mass_factor;
        assert!(f != 1.0);
        let nominal = study.panto.strip().mass;
        let own = run.pantographs()[0].model;
        assert!(!std::ptr::eq(
            own as *const _ as *const u8,
            &study.panto as *const _ as *const u8
        ));
        assert_eq!(models.len(), 1);
        let heavy = FlexiblePantograph::new(&{
            let mut c = scenario.setup.pantograph.clone();
            c.strip.graphite.density *= f;
            c.strip.carrier.density *= f;
            c
        })
        .unwrap();
        assert!((heavy.strip().mass - f * nominal).abs() < 1e-12 * nominal);
        use panhead_pantograph::Pantograph;
        assert_eq!(own.mass(), heavy.mass());
        assert_ne!(own.mass(), study.panto.mass());
        let bad = crate::Scenario::from_toml_str("strip_mass_scatter = 0.5\n").unwrap_err();
        assert!(bad.to_string().contains("strip_mass_scatter"), "{bad}");
    }

    #[test]
    fn stored_setups_without_the_saturation_read_as_the_straight_line() {
        let mut value = serde_json::to_value(StudySetup::default()).unwrap();
        // Written today: the key is there and kept.
        StudySetup::legacy_json(&mut value);
        let today: StudySetup = serde_json::from_value(value.clone()).unwrap();
        assert_eq!(today.deviation_saturation_m, Some(DEFAULT_SATURATION));
        assert!(today.detection_one_per_span);
        assert_eq!(today.detection().span, Some(55.0));
        // Written before they existed: the straight line and every extremum.
        for key in ["deviation_saturation_m", "detection_one_per_span"] {
            value.as_object_mut().unwrap().remove(key);
        }
        StudySetup::legacy_json(&mut value);
        let old: StudySetup = serde_json::from_value(value).unwrap();
        assert_eq!(old.deviation_saturation_m, None);
        assert!(!old.detection_one_per_span && old.detection().span.is_none());
        // A file a user writes takes today's default for what it leaves out.
        let user: StudySetup = toml::from_str("[processing.band]\nfmin = 8.0\n").unwrap();
        assert_eq!(user.deviation_saturation_m, Some(DEFAULT_SATURATION));
        assert!(user.detection_one_per_span);
        let bad: StudySetup = toml::from_str("deviation_saturation_m = [0.46, 0.05]\n").unwrap();
        assert!(bad
            .validate()
            .unwrap_err()
            .to_string()
            .contains("deviation_saturation_m"));
    }
}
