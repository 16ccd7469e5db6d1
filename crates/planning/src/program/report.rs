//! What a run reports: per statement, in sum, the objects and the recorded samples.

use linkwork_geometry::Pose;

/// What one statement did.
#[derive(Debug, Clone, PartialEq)]
pub struct StatementReport {
    /// Its index in the program.
    pub index: usize,
    /// Its name (`movej`, …).
    pub op: &'static str,
    /// Wall-clock time spent computing its motion (IK, planning, checks), s.
    pub planning_time: f64,
    /// The manager's time (s) at which it started and ended (the end after settling).
    pub start: f64,
    /// As `start`.
    pub end: f64,
    /// The motion's duration (s; 0 for statements that do not move).
    pub motion_time: f64,
    /// RMS over joints and ticks of `q_d − q` while it ran (rad or m).
    pub rms_error: f64,
    /// The largest `|q_d − q|` of any joint while it ran.
    pub max_error: f64,
    /// Per joint, the largest `|τ|` commanded (N·m or N; 0 under a position servo).
    pub peak_effort: Vec<f64>,
    /// Cartesian moves: the largest distance (m) of the tool from its path between set points.
    pub deviation: f64,
    /// Planned motions: the planner's samples and the path's joint-space length.
    pub planned: Option<(usize, f64)>,
}

/// An object of the cell at the end of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectReport {
    /// Its name.
    pub name: String,
    /// `X_W,O` (from the simulator when it simulates the object).
    pub pose: Pose,
    /// Whether the tool holds it.
    pub held: bool,
    /// Whether the system simulates it (else the runner carried it with the tool).
    pub simulated: bool,
}

/// One recorded instant of a run ([`RunOptions::record_every`](super::RunOptions::record_every)).
#[derive(Debug, Clone, PartialEq)]
pub struct RecordSample {
    /// The manager's time (s).
    pub t: f64,
    /// The statement running.
    pub statement: usize,
    /// Measured joint positions (rad or m, model order).
    pub q: Vec<f64>,
    /// The reference at `t`.
    pub reference: Vec<f64>,
    /// Efforts commanded (N·m or N; zeros under a position servo).
    pub effort: Vec<f64>,
    /// `X_W,O` of every object, in the cell's order.
    pub objects: Vec<Pose>,
}

/// What a run did, statement by statement, and in sum.
#[derive(Debug, Clone, PartialEq)]
pub struct ProgramReport {
    /// The moving joints (model order).
    pub joints: Vec<String>,
    /// The statements that completed.
    pub statements: Vec<StatementReport>,
    /// Servo ticks run.
    pub ticks: u64,
    /// Updates of the trajectory level.
    pub trajectory_updates: u64,
    /// The manager's time at the end (s).
    pub duration: f64,
    /// Sum of the statements' motion times (s).
    pub motion_time: f64,
    /// Sum of the statements' planning times (wall clock, s).
    pub planning_time: f64,
    /// RMS over every tick of every statement and joint of `q_d − q`.
    pub rms_error: f64,
    /// The largest `|q_d − q|` of any joint at any tick.
    pub max_error: f64,
    /// Per joint, the largest `|τ|` commanded.
    pub peak_effort: Vec<f64>,
    /// The objects at the end.
    pub objects: Vec<ObjectReport>,
    /// The recorded samples.
    pub records: Vec<RecordSample>,
}

/// Errors and efforts over one statement.
pub(crate) struct Stats {
    pub(crate) sum: f64,
    reported: f64,
    pub(crate) count: u64,
    pub(crate) max: f64,
    pub(crate) peak: Vec<f64>,
    /// The last tick's worst joint and `|e|`.
    pub(crate) last_worst: (usize, f64),
}

impl Stats {
    pub(crate) fn new(n: usize) -> Self {
        Stats {
            sum: 0.0,
            reported: 0.0,
            count: 0,
            max: 0.0,
            peak: vec![0.0; n],
            last_worst: (0, 0.0),
        }
    }

    /// The part of `sum` not yet handed to the run's total.
    pub(crate) fn sum_delta(&mut self) -> f64 {
        let d = self.sum - self.reported;
        self.reported = self.sum;
        d
    }

    pub(crate) fn into_report(self, report: &mut StatementReport) {
        report.rms_error = (self.sum / self.count.max(1) as f64).sqrt();
        report.max_error = self.max;
        report.peak_effort = self.peak;
    }
}
