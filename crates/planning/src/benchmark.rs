//! OMPL's benchmark log format, written from linkwork [`Plan`]s: the text that OMPL's
//! `Benchmark::saveResultsToStream` writes and `ompl_benchmark_statistics.py` (and so Planner
//! Arena) reads into its SQLite database — so that linkwork's planners can be compared with
//! OMPL's in the tools OMPL users already have.
//!
//! The layout (one item a line; `N` a count, the lines it counts following it):
//!
//! ```text
//! linkwork version 0.1.0
//! Experiment NAME
//! N experiment properties          name TYPE = value, N lines
//! Running on HOST
//! Starting at 2026-12-17 16:40:00
//! <<<|                             the setup, any number of lines
//! |>>>
//! <<<|                             the CPU, any number of lines
//! |>>>
//! SEED is the random seed
//! T seconds per run                the time limit
//! M MB per run                     the memory limit
//! R runs per planner
//! T seconds spent to collect the data
//! 1 enum type
//! status|Unknown status|Invalid start|…       the planner status names, in OMPL's order
//! P planners
//!   NAME                           per planner:
//!   N common properties            name = value, N lines (the planner's settings)
//!   N properties for each run      name TYPE, N lines, sorted
//!   R runs                         one line a run: each property's value and "; "
//!   .
//! ```
//!
//! A property's name ends in its type (`REAL`, `INTEGER`, `BOOLEAN`, `ENUM`, `STRING`), which
//! becomes the column type of the database. The names a planner's runs use here are OMPL's
//! (`time REAL`, `solved BOOLEAN`, `status ENUM`, `solution length REAL`, …; see
//! [`Run::from_plan`]). Nothing here reads a clock or a file: the caller times the runs, supplies
//! the date and host, and writes the text where it wants it.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use crate::error::{Error, Result};
use crate::rrt::Plan;

/// The outcome of a run, numbered as OMPL's `ompl::base::PlannerStatus::StatusType` (the value
/// of the `status ENUM` property).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// `UNKNOWN` (0).
    Unknown = 0,
    /// `INVALID_START` (1).
    InvalidStart = 1,
    /// `INVALID_GOAL` (2).
    InvalidGoal = 2,
    /// `UNRECOGNIZED_GOAL_TYPE` (3).
    UnrecognizedGoalType = 3,
    /// `TIMEOUT` (4): the time (or, for linkwork, the sample) limit ended the run.
    Timeout = 4,
    /// `APPROXIMATE_SOLUTION` (5).
    ApproximateSolution = 5,
    /// `EXACT_SOLUTION` (6).
    ExactSolution = 6,
    /// `CRASH` (7).
    Crash = 7,
    /// `ABORT` (8): linkwork's "the path failed its re-check".
    Abort = 8,
    /// `INFEASIBLE` (9).
    Infeasible = 9,
}

/// The names of the ten statuses on the log's enum line, as OMPL 2.0's
/// `PlannerStatus::asString` spells them (it has no name of its own for `ABORT` and
/// `INFEASIBLE`).
pub const STATUS_NAMES: [&str; 10] = [
    "Unknown status",
    "Invalid start",
    "Invalid goal",
    "Unrecognized goal type",
    "Timeout",
    "Approximate solution",
    "Exact solution",
    "Crash",
    "Unknown status",
    "Unknown status",
];

/// A property value; its variant gives the type word the property's name ends in.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A real number (`REAL`), e.g. a time in s; a non-finite one is written `nan` or `inf`,
    /// which the reader stores as NULL.
    Real(f64),
    /// An integer (`INTEGER`), e.g. a count.
    Integer(i64),
    /// A flag (`BOOLEAN`), written `1` or `0` as OMPL does.
    Boolean(bool),
    /// A planner status (`ENUM`).
    Status(Status),
    /// Text (`STRING`) without `;` or line breaks.
    Text(String),
}

impl Value {
    fn type_word(&self) -> &'static str {
        match self {
            Value::Real(_) => "REAL",
            Value::Integer(_) => "INTEGER",
            Value::Boolean(_) => "BOOLEAN",
            Value::Status(_) => "ENUM",
            Value::Text(_) => "STRING",
        }
    }

    fn text(&self) -> String {
        match self {
            Value::Real(x) if x.is_nan() => "nan".into(),
            Value::Real(x) if x.is_infinite() => "inf".into(),
            Value::Real(x) => format!("{x}"),
            Value::Integer(n) => n.to_string(),
            Value::Boolean(b) => u8::from(*b).to_string(),
            Value::Status(s) => (*s as u8).to_string(),
            Value::Text(t) => t.clone(),
        }
    }
}

/// `Err` unless `s` is one non-empty line without `;`, `=` (when `no_equals`) or surrounding
/// spaces: what the reader can split back out.
fn check_token(what: &str, s: &str, no_equals: bool) -> Result<()> {
    let bad = if s.is_empty() {
        Some("is empty")
    } else if s.contains(['\n', '\r']) {
        Some("has a line break")
    } else if s.contains(';') {
        Some("has a ';'")
    } else if no_equals && s.contains('=') {
        Some("has a '='")
    } else if s.trim() != s {
        Some("starts or ends with white space")
    } else {
        None
    };
    match bad {
        Some(reason) => {
            Err(Error::Invalid { what: format!("{what} \"{s}\""), reason: reason.into() })
        }
        None => Ok(()),
    }
}

/// The values of one run, by property name (`"time REAL"` …), in OMPL's order of names.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Run {
    values: BTreeMap<String, String>,
}

impl Run {
    /// A run with no properties.
    pub fn new() -> Self {
        Run::default()
    }

    /// The run with the property `name` (without its type word, e.g. `"time"`) set to `value`.
    ///
    /// # Errors
    /// [`Error::Invalid`] for a name or a text value that the log cannot hold: empty, with a line
    /// break, a `;` or a `=`, or with white space around it.
    pub fn with(mut self, name: &str, value: Value) -> Result<Self> {
        check_token("run property", name, true)?;
        if let Value::Text(t) = &value {
            check_token(&format!("value of \"{name}\""), t, false)?;
        }
        self.values.insert(format!("{name} {}", value.type_word()), value.text());
        Ok(self)
    }

    /// The run of `plan`, which took `time` s (measured by the caller), with OMPL's property
    /// names: `time REAL`, `solved BOOLEAN`, `status ENUM` always; for a solved plan also
    /// `approximate solution BOOLEAN` (0), `solution difference REAL` (0),
    /// `solution length REAL` (before shortcutting), `correct solution BOOLEAN` (1: every
    /// returned path passed the dense re-check) and — when `simplified` (the plan was made with
    /// [`PlanOptions::simplify`](crate::PlanOptions::simplify)) — `simplified solution length
    /// REAL`, `simplified solution segments INTEGER` and `simplified correct solution BOOLEAN`,
    /// else `solution segments INTEGER`. linkwork's own: `samples INTEGER` and
    /// `state checks INTEGER` ([`Plan::samples`], [`Plan::checks`]).
    pub fn from_plan(plan: &Plan, time: f64, simplified: bool) -> Self {
        let mut v = BTreeMap::new();
        let mut put = |name: &str, value: Value| {
            v.insert(format!("{name} {}", value.type_word()), value.text());
        };
        let status = if plan.solved {
            Status::ExactSolution
        } else if plan.reason == "time limit" || plan.reason == "sample limit" {
            Status::Timeout
        } else {
            Status::Abort
        };
        put("time", Value::Real(time));
        put("solved", Value::Boolean(plan.solved));
        put("status", Value::Status(status));
        let count = |n: usize| Value::Integer(i64::try_from(n).unwrap_or(i64::MAX));
        put("samples", count(plan.samples));
        put("state checks", Value::Integer(i64::try_from(plan.checks).unwrap_or(i64::MAX)));
        if plan.solved {
            let segments = count(plan.path.len().saturating_sub(1));
            put("approximate solution", Value::Boolean(false));
            put("solution difference", Value::Real(0.0));
            put("solution length", Value::Real(plan.raw_length));
            put("correct solution", Value::Boolean(true));
            if simplified {
                put("simplified solution length", Value::Real(plan.length));
                put("simplified solution segments", segments);
                put("simplified correct solution", Value::Boolean(true));
            } else {
                put("solution segments", segments);
            }
        }
        Run { values: v }
    }

    /// The number of properties set.
    pub fn len(&self) -> usize {
        self.values.len()
    }

    /// Whether no property is set.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }
}

/// One planner (configuration) of an experiment and its runs.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerRuns {
    /// The planner's name, e.g. `geometric_RRTConnect` (OMPL prefixes `geometric_`).
    pub name: String,
    /// Its settings, `(name, value)`, e.g. `("range", "2.828")`; written sorted by name.
    pub settings: Vec<(String, String)>,
    /// Its runs.
    pub runs: Vec<Run>,
}

/// A benchmark experiment: the header of the log and every planner's runs.
#[derive(Debug, Clone, PartialEq)]
pub struct Experiment {
    /// The experiment's name: one word (the reader keeps the last word of the line).
    pub name: String,
    /// The library and version of the first line, e.g. `("linkwork", "0.1.0")`.
    pub library: (String, String),
    /// Extra experiment properties `(name TYPE, value)`, e.g. `("dimension INTEGER", "7")`.
    pub properties: Vec<(String, String)>,
    /// The machine's name: one word.
    pub host: String,
    /// When the experiment started, `YYYY-MM-DD hh:mm:ss` (OMPL's `%F %T`).
    pub started_at: String,
    /// The problem's description (any lines).
    pub setup: String,
    /// The CPU's description (any lines).
    pub cpu_info: String,
    /// The random seed of the experiment.
    pub seed: u64,
    /// The time limit of a run, s.
    pub time_limit: f64,
    /// The memory limit of a run, MB.
    pub memory_limit: f64,
    /// The runs asked of each planner.
    pub run_count: usize,
    /// The time the whole experiment took, s.
    pub total_time: f64,
    /// The planners and their runs.
    pub planners: Vec<PlannerRuns>,
}

/// Lines between `<<<|` and `|>>>`: `text`, ending with a line break, with no line that would
/// end the block early.
fn block(what: &str, text: &str) -> Result<String> {
    if text.lines().any(|l| l.starts_with("|>>>")) {
        return Err(Error::Invalid {
            what: what.into(),
            reason: "has a line starting with \"|>>>\", which would end its block".into(),
        });
    }
    let mut s = String::from(text);
    if !s.is_empty() && !s.ends_with('\n') {
        s.push('\n');
    }
    Ok(s)
}

fn one_word(what: &str, s: &str) -> Result<()> {
    if s.is_empty() || s.contains(char::is_whitespace) {
        return Err(Error::Invalid {
            what: format!("{what} \"{s}\""),
            reason: "must be one word (the reader keeps the last word of its line)".into(),
        });
    }
    Ok(())
}

impl Experiment {
    /// The experiment as the text of an OMPL benchmark log (see the [module](self) docs).
    ///
    /// # Errors
    /// [`Error::Invalid`] for what the log cannot hold: a name, host or library that is not one
    /// word, a planner name, setting or property that is empty or has a line break or a `;`, an
    /// experiment property whose name does not end in a type word, a setup or CPU text with a
    /// line starting `|>>>`, or no planner at all (OMPL writes no log then either).
    pub fn to_log(&self) -> Result<String> {
        one_word("experiment name", &self.name)?;
        one_word("host", &self.host)?;
        one_word("library", &self.library.0)?;
        one_word("library version", &self.library.1)?;
        check_token("start time", &self.started_at, true)?;
        if self.planners.is_empty() {
            return Err(Error::Invalid {
                what: "experiment".into(),
                reason: "has no planners".into(),
            });
        }
        let mut out = String::new();
        // Writing to a String cannot fail; the results are ignored for that reason.
        let _ = writeln!(out, "{} version {}", self.library.0, self.library.1);
        let _ = writeln!(out, "Experiment {}", self.name);
        let _ = writeln!(out, "{} experiment properties", self.properties.len());
        for (name, value) in &self.properties {
            check_token("experiment property", name, true)?;
            check_token(&format!("value of \"{name}\""), value, false)?;
            let typed = name
                .rsplit(' ')
                .next()
                .is_some_and(|t| ["REAL", "INTEGER", "BOOLEAN", "ENUM", "STRING"].contains(&t));
            if !typed || !name.contains(' ') {
                return Err(Error::Invalid {
                    what: format!("experiment property \"{name}\""),
                    reason: "must end in its type: REAL, INTEGER, BOOLEAN, ENUM or STRING".into(),
                });
            }
            let _ = writeln!(out, "{name} = {value}");
        }
        let _ = writeln!(out, "Running on {}", self.host);
        let _ = writeln!(out, "Starting at {}", self.started_at);
        let _ = write!(out, "<<<|\n{}|>>>\n", block("setup", &self.setup)?);
        let _ = write!(out, "<<<|\n{}|>>>\n", block("cpu info", &self.cpu_info)?);
        let _ = writeln!(out, "{} is the random seed", self.seed);
        let _ = writeln!(out, "{} seconds per run", Value::Real(self.time_limit).text());
        let _ = writeln!(out, "{} MB per run", Value::Real(self.memory_limit).text());
        let _ = writeln!(out, "{} runs per planner", self.run_count);
        let _ = writeln!(
            out,
            "{} seconds spent to collect the data",
            Value::Real(self.total_time).text()
        );
        let _ = writeln!(out, "1 enum type\nstatus|{}", STATUS_NAMES.join("|"));
        let _ = writeln!(out, "{} planners", self.planners.len());
        for planner in &self.planners {
            check_token("planner name", &planner.name, false)?;
            let _ = writeln!(out, "{}", planner.name);
            let mut settings: Vec<&(String, String)> = planner.settings.iter().collect();
            settings.sort();
            let _ = writeln!(out, "{} common properties", settings.len());
            for (name, value) in settings {
                check_token(&format!("setting of {}", planner.name), name, true)?;
                check_token(&format!("value of setting \"{name}\""), value, false)?;
                let _ = writeln!(out, "{name} = {value}");
            }
            // Every property any run has, sorted: a run without one leaves its value empty.
            let names: std::collections::BTreeSet<&String> =
                planner.runs.iter().flat_map(|r| r.values.keys()).collect();
            let _ = writeln!(out, "{} properties for each run", names.len());
            for name in &names {
                let _ = writeln!(out, "{name}");
            }
            let _ = writeln!(out, "{} runs", planner.runs.len());
            for run in &planner.runs {
                for name in &names {
                    let _ = write!(out, "{}; ", run.values.get(*name).map_or("", String::as_str));
                }
                out.push('\n');
            }
            out.push_str(".\n");
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A planner as read back: its name, settings, property names and runs.
    type ParsedPlanner = (String, Vec<String>, Vec<String>, Vec<Vec<String>>);

    /// What the reader takes from a log: the header values and per planner its name, settings,
    /// property names and runs (values split at "; ").
    #[derive(Debug)]
    struct Parsed {
        library: String,
        version: String,
        name: String,
        properties: Vec<(String, String)>,
        host: String,
        date: String,
        setup: String,
        cpu: String,
        seed: u64,
        time_limit: f64,
        run_count: usize,
        enums: Vec<String>,
        planners: Vec<ParsedPlanner>,
    }

    /// A reader of the format, written from the layout of `ompl_benchmark_statistics.py`'s
    /// `readBenchmarkLog`: each line is checked for the words it must have.
    fn parse(text: &str) -> Result<Parsed, String> {
        let mut lines = text.split_inclusive('\n').map(|l| l.strip_suffix('\n').unwrap_or(l));
        let mut next = |what: &str| lines.next().ok_or_else(|| format!("no {what} line"));
        fn count(line: &str, tail: &str) -> Result<usize, String> {
            let n =
                line.strip_suffix(tail).ok_or_else(|| format!("\"{line}\": not \"N{tail}\""))?;
            n.parse().map_err(|_| format!("\"{line}\": no count"))
        }
        let first = next("version")?;
        let words: Vec<&str> = first.split(' ').collect();
        let [library, "version", version] = words[..] else {
            return Err(format!("first line \"{first}\""));
        };
        let name = next("experiment")?.strip_prefix("Experiment ").ok_or("no Experiment")?;
        let n = count(next("experiment properties")?, " experiment properties")?;
        let mut properties = Vec::new();
        for _ in 0..n {
            let (k, v) = next("property")?.split_once(" = ").ok_or("property without =")?;
            properties.push((k.to_owned(), v.to_owned()));
        }
        let host = next("host")?.strip_prefix("Running on ").ok_or("no Running on")?.to_owned();
        let date = next("date")?.strip_prefix("Starting at ").ok_or("no Starting at")?.to_owned();
        let mut block = |what: &str| -> Result<String, String> {
            if next(what)? != "<<<|" {
                return Err(format!("no <<<| before {what}"));
            }
            let mut s = String::new();
            loop {
                let l = next(what)?;
                if l.starts_with("|>>>") {
                    return Ok(s);
                }
                s.push_str(l);
                s.push('\n');
            }
        };
        let (setup, cpu) = (block("setup")?, block("cpu")?);
        let seed = count(next("seed")?, " is the random seed")? as u64;
        let line = next("time limit")?;
        let time_limit: f64 = line
            .strip_suffix(" seconds per run")
            .and_then(|t| t.parse().ok())
            .ok_or(format!("\"{line}\""))?;
        let line = next("memory limit")?;
        line.strip_suffix(" MB per run").ok_or(format!("\"{line}\""))?;
        let run_count = count(next("run count")?, " runs per planner")?;
        let line = next("total time")?;
        line.strip_suffix(" seconds spent to collect the data").ok_or(format!("\"{line}\""))?;
        if count(next("enum count")?, " enum type")? != 1 {
            return Err("not one enum".into());
        }
        let enums: Vec<String> = next("enum")?.split('|').map(str::to_owned).collect();
        let n = count(next("planner count")?, " planners")?;
        let mut planners = Vec::new();
        for _ in 0..n {
            let planner = next("planner")?.to_owned();
            let k = count(next("common properties")?, " common properties")?;
            let settings = (0..k)
                .map(|_| next("setting").map(str::to_owned))
                .collect::<Result<Vec<_>, _>>()?;
            let k = count(next("run properties")?, " properties for each run")?;
            let names = (0..k)
                .map(|_| next("run property").map(str::to_owned))
                .collect::<Result<Vec<_>, _>>()?;
            for name in &names {
                let t = name.rsplit(' ').next().unwrap_or("");
                if !["REAL", "INTEGER", "BOOLEAN", "ENUM", "STRING"].contains(&t) {
                    return Err(format!("property \"{name}\" without a type"));
                }
            }
            let r = count(next("runs")?, " runs")?;
            let mut runs = Vec::new();
            for _ in 0..r {
                let line = next("run")?;
                let mut values: Vec<String> = line.split("; ").map(str::to_owned).collect();
                if values.pop().as_deref() != Some("") || values.len() != names.len() {
                    return Err(format!("run \"{line}\" has not {} values", names.len()));
                }
                runs.push(values);
            }
            if next("end of planner")? != "." {
                return Err("no . after the runs".into());
            }
            planners.push((planner, settings, names, runs));
        }
        if lines.next().is_some() {
            return Err("text after the last planner".into());
        }
        Ok(Parsed {
            library: library.into(),
            version: version.into(),
            name: name.into(),
            properties,
            host,
            date,
            setup,
            cpu,
            seed,
            time_limit,
            run_count,
            enums,
            planners,
        })
    }

    fn plan(solved: bool, reason: &'static str) -> Plan {
        let path =
            if solved { vec![vec![0.0, 0.0], vec![3.0, 4.0], vec![3.0, 5.0]] } else { vec![] };
        Plan {
            solved,
            length: if solved { 6.0 } else { 0.0 },
            raw_length: if solved { 7.5 } else { 0.0 },
            path,
            samples: 12,
            checks: 345,
            reason,
            graph: Vec::new(),
            graph_states: Vec::new(),
        }
    }

    fn experiment() -> Experiment {
        let runs = |simplified: bool| {
            vec![
                Run::from_plan(&plan(true, ""), 0.25e-3, simplified),
                Run::from_plan(&plan(false, "time limit"), 10.0, simplified),
                Run::from_plan(&plan(true, ""), 1.5e-3, simplified),
            ]
        };
        Experiment {
            name: "narrow_passage".into(),
            library: ("linkwork".into(), "0.1.0".into()),
            properties: vec![("dimension INTEGER".into(), "2".into())],
            host: "box".into(),
            started_at: "2026-12-17 16:40:00".into(),
            setup: "a 10 x 10 world\ngap 0.05".into(),
            cpu_info: String::new(),
            seed: 7,
            time_limit: 10.0,
            memory_limit: 4096.0,
            run_count: 3,
            total_time: 10.00175,
            planners: vec![
                PlannerRuns {
                    name: "linkwork_RRTConnect".into(),
                    settings: vec![
                        ("range".into(), "2.8".into()),
                        ("intermediate_states".into(), "0".into()),
                    ],
                    runs: runs(false),
                },
                PlannerRuns {
                    name: "linkwork_RRTConnect_simplified".into(),
                    settings: vec![],
                    runs: runs(true),
                },
            ],
        }
    }

    #[test]
    fn the_log_reads_back_with_its_counts_and_values() {
        let text = experiment().to_log().unwrap();
        let p = parse(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!((p.library.as_str(), p.version.as_str()), ("linkwork", "0.1.0"));
        assert_eq!(p.name, "narrow_passage");
        assert_eq!(p.properties, vec![("dimension INTEGER".to_owned(), "2".to_owned())]);
        assert_eq!((p.host.as_str(), p.date.as_str()), ("box", "2026-12-17 16:40:00"));
        assert_eq!((p.setup.as_str(), p.cpu.as_str()), ("a 10 x 10 world\ngap 0.05\n", ""));
        assert_eq!((p.seed, p.time_limit, p.run_count), (7, 10.0, 3));
        assert_eq!(p.enums.len(), 11);
        assert_eq!((p.enums[0].as_str(), p.enums[7].as_str()), ("status", "Exact solution"));
        assert_eq!(p.planners.len(), 2);
        let (name, settings, names, runs) = &p.planners[0];
        assert_eq!(name, "linkwork_RRTConnect");
        // Settings sorted by name, as OMPL writes its std::map.
        assert_eq!(settings, &["intermediate_states = 0", "range = 2.8"]);
        assert_eq!(runs.len(), 3);
        let mut sorted = names.clone();
        sorted.sort();
        assert_eq!(&sorted, names, "property names are written sorted");
        let value = |run: usize, name: &str| {
            let i = names.iter().position(|n| n == name).unwrap_or_else(|| panic!("{name}"));
            runs[run][i].clone()
        };
        assert_eq!(value(0, "time REAL"), "0.00025");
        assert_eq!(value(0, "solved BOOLEAN"), "1");
        assert_eq!(value(0, "status ENUM"), "6");
        assert_eq!(value(0, "solution length REAL"), "7.5");
        assert_eq!(value(0, "solution segments INTEGER"), "2");
        assert_eq!(value(0, "state checks INTEGER"), "345");
        // The unsolved run: a timeout, its solution columns empty.
        assert_eq!(value(1, "solved BOOLEAN"), "0");
        assert_eq!(value(1, "status ENUM"), "4");
        assert_eq!(value(1, "solution length REAL"), "");
        // Simplified runs: the raw and the simplified length.
        let (_, settings, names, runs) = &p.planners[1];
        assert!(settings.is_empty());
        let i = names.iter().position(|n| n == "simplified solution length REAL").unwrap();
        let j = names.iter().position(|n| n == "solution length REAL").unwrap();
        assert_eq!((runs[2][i].as_str(), runs[2][j].as_str()), ("6", "7.5"));
        assert!(!names.contains(&"solution segments INTEGER".to_owned()));
        // Positive control of the parser: a run with a value short is refused.
        let broken = text.replacen("0.00025; ", "", 1);
        assert!(parse(&broken).unwrap_err().contains("values"), "{broken}");
        assert!(parse(&text.replacen(".\n", "", 1)).is_err());
    }

    #[test]
    fn the_parser_reads_a_log_ompl_wrote_and_ours_has_its_shape() {
        // Written by OMPL 2.0.1's own Benchmark (its PyPI wheel): RRTConnect, 2 runs, on a 2-D
        // wall with a gap (`xtask/compare/ompl_planning.py reference-log` makes another).
        let text = include_str!("../tests/fixtures/ompl_benchmark.log");
        let p = parse(text).unwrap();
        assert_eq!((p.library.as_str(), p.version.as_str()), ("OMPL", "2.0.1"));
        assert_eq!((p.name.as_str(), p.run_count, p.time_limit), ("try", 2, 1.0));
        assert!(p.setup.contains("Properties of benchmarked planners"), "{}", p.setup);
        assert!(p.cpu.contains("Architecture"));
        assert_eq!(p.planners.len(), 1);
        let (name, settings, names, runs) = &p.planners[0];
        assert_eq!(
            (name.as_str(), settings.len(), names.len(), runs.len()),
            ("geometric_RRTConnect", 7, 23, 2)
        );
        // The status names are OMPL's, word for word, and every name linkwork writes for a run
        // is one OMPL writes too, or linkwork's own two counts.
        let ours = parse(&experiment().to_log().unwrap()).unwrap();
        assert_eq!(ours.enums, p.enums);
        for n in ours.planners.iter().flat_map(|pl| pl.2.iter()) {
            assert!(
                names.contains(n) || n == "samples INTEGER" || n == "state checks INTEGER",
                "{n} is not one of OMPL's run properties"
            );
        }
    }

    #[test]
    fn runs_from_plans_use_ompls_names_and_statuses() {
        let solved = Run::from_plan(&plan(true, ""), 0.1, false);
        assert_eq!(solved.len(), 10);
        assert_eq!(Run::from_plan(&plan(true, ""), 0.1, true).len(), 12);
        assert_eq!(solved.values["status ENUM"], "6");
        let failed = Run::from_plan(&plan(false, "the path failed its re-check"), 0.1, true);
        assert_eq!(failed.values["status ENUM"], (Status::Abort as u8).to_string());
        assert_eq!(failed.len(), 5);
        let sampled = Run::from_plan(&plan(false, "sample limit"), f64::NAN, false);
        assert_eq!(sampled.values["status ENUM"], "4");
        assert_eq!(sampled.values["time REAL"], "nan");
        let custom = Run::new()
            .with("time", Value::Real(f64::INFINITY))
            .unwrap()
            .with("note", Value::Text("ok".into()))
            .unwrap();
        assert_eq!(custom.values["time REAL"], "inf");
        assert_eq!(custom.values["note STRING"], "ok");
        assert_eq!(STATUS_NAMES[Status::Infeasible as usize], "Unknown status");
    }

    #[test]
    fn what_the_log_cannot_hold_is_named() {
        let err = |e: Experiment| e.to_log().unwrap_err().to_string();
        let mut e = experiment();
        e.name = "two words".into();
        assert!(err(e).contains("experiment name \"two words\""));
        let mut e = experiment();
        e.host = String::new();
        assert!(err(e).contains("host"));
        let mut e = experiment();
        e.planners.clear();
        assert!(err(e).contains("has no planners"));
        let mut e = experiment();
        e.planners[0].name = "a;b".into();
        assert!(err(e).contains("planner name \"a;b\": has a ';'"));
        let mut e = experiment();
        e.setup = "ok\n|>>> early".into();
        assert!(err(e).contains("setup"));
        let mut e = experiment();
        e.properties.push(("untyped".into(), "1".into()));
        assert!(err(e).contains("experiment property \"untyped\""));
        let mut e = experiment();
        e.planners[1].settings.push(("range".into(), "1\n2".into()));
        assert!(err(e).contains("line break"));
        assert!(
            Run::new().with("a = b", Value::Integer(1)).unwrap_err().to_string().contains("'='")
        );
        assert!(Run::new().with("x", Value::Text("a; b".into())).is_err());
        assert!(Run::new().with(" x", Value::Boolean(true)).is_err());
    }
}
