//! `cargo xtask bench-compare planning [--seeds N] [--rounds N]`: linkwork's RRT-Connect and
//! OMPL's RRTConnect (the `ompl` wheel of `xtask/compare/requirements.txt`, through its Python
//! bindings, `xtask/compare/ompl_planning.py`) on the same box problems and seeds (1 … N, default
//! 50), each solve timed alone, side by side in one run.
//!
//! A round runs linkwork's `planning` bench (`crates/planning/benches/planning.rs`, which also
//! writes the problems for the OMPL side and linkwork's runs as OMPL benchmark logs), then OMPL,
//! then linkwork again, and takes the mean of linkwork's two medians (the same symmetry as the
//! other suites, with the cheap side run twice). Both sides check motions state by state every
//! 0.002 × the bounds' diagonal (OMPL's resolution is a fraction of the space's maximum extent,
//! which for a RealVectorStateSpace is that diagonal); linkwork's exact segment test is a
//! separate row. OMPL's validity checker is Python: its share of OMPL's time is measured, and
//! OMPL's time less the checker body and less the cost of calling Python from C++ is the
//! estimate of OMPL with a free checker. linkwork's logs and one log of OMPL's own `Benchmark`
//! are read back with OMPL's `readBenchmarkLog` (the reader of `ompl_benchmark_statistics.py`).
//! Results: `target/compare/planning/results.json`.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Stdio};

use anyhow::{Context, Result, bail};
use serde_json::{Value, json};

use crate::{cargo, oracle, run_command};

/// The problems of the bench, in its order.
const PROBLEMS: [&str; 3] = ["narrow_passage", "hypercube_7d", "lattice_3d"];
/// linkwork's ways of solving, as the bench names them.
const VARIANTS: [&str; 4] = ["discretized", "discretized_simplified", "exact", "exact_simplified"];
/// The speed-up of issue 17's acceptance: linkwork ≥ 20× faster than OMPL's RRTConnect.
const ACCEPTANCE: f64 = 20.0;

/// The figures of one round, by `problem/figure`.
type Figures = BTreeMap<String, f64>;

pub(crate) fn run(root: &Path, rounds: usize, args: &[&str]) -> Result<()> {
    let mut seeds = 50usize;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match *a {
            "--seeds" => {
                let n = it.next().context("--seeds needs a number")?;
                seeds = n
                    .parse()
                    .ok()
                    .filter(|s| *s > 0)
                    .with_context(|| format!("--seeds: \"{n}\" is not a positive number"))?;
            }
            other => {
                bail!("bench-compare planning: unknown argument \"{other}\"; known: --seeds N")
            }
        }
    }
    println!("load before: {}", super::load_average());
    let python = oracle::python_with(root, &[oracle::ORACLE_REQUIREMENTS, super::REQUIREMENTS])?;
    let dir = root.join("target/compare/planning");
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let path = |name: &str| dir.join(name).to_string_lossy().into_owned();
    let script = root.join("xtask/compare/ompl_planning.py").to_string_lossy().into_owned();
    let py = python.to_string_lossy().into_owned();
    let mut bench = vec!["bench", "-p", "linkwork-planning", "--bench", "planning", "--no-run"];
    run_command(root, &cargo(), &bench, &[])?;
    bench.pop();
    let seeds_text = seeds.to_string();
    let (problems, before, after, ompl) = (
        path("problems.json"),
        path("linkwork_before.json"),
        path("linkwork_after.json"),
        path("ompl.json"),
    );
    let logs = dir.to_string_lossy().into_owned();
    let linkwork = |out: &str| -> Result<()> {
        let mut a = bench.clone();
        a.extend([
            "--",
            "--seeds",
            &seeds_text,
            "--problems",
            &problems,
            "--out",
            out,
            "--logs",
            &logs,
        ]);
        run_command(root, &cargo(), &a, &[])
    };

    let mut measured = Vec::new();
    let mut last = Value::Null;
    for round in 1..=rounds {
        if rounds > 1 {
            println!("\n==> round {round} of {rounds}");
        }
        linkwork(&before)?;
        run_command(root, &py, &[&script, "solve", &problems, &seeds_text, &ompl], &[])?;
        linkwork(&after)?;
        let (figures, detail) = figures(&read(&before)?, &read(&after)?, &read(&ompl)?, seeds)?;
        measured.push(figures);
        last = detail;
    }

    // linkwork's logs, and OMPL's own log of the first problem, through OMPL's reader.
    let reference = path("ompl_reference.log");
    run_command(root, &py, &[&script, "reference-log", &problems, &reference], &[])?;
    let mut read_back = Vec::new();
    let mut log_args = vec![script.clone(), "check-logs".into(), path("benchmark.db")];
    log_args.extend(PROBLEMS.iter().map(|p| path(&format!("linkwork_{p}.log"))));
    log_args.push(reference);
    let out = Command::new(&python)
        .args(&log_args)
        .current_dir(root)
        .stderr(Stdio::null())
        .output()
        .context("cannot run ompl_planning.py check-logs")?;
    if !out.status.success() {
        bail!("OMPL's readBenchmarkLog refused the logs ({})", out.status);
    }
    let experiments: Value = serde_json::from_slice(&out.stdout).context("check-logs output")?;
    check_read_back(&experiments, seeds)?;
    read_back.push(experiments);

    let summary = median_of_rounds(&measured);
    print_table(&summary, &last, seeds, rounds);
    let results = json!({
        "seeds": seeds,
        "rounds": rounds,
        "load_after": super::load_average(),
        "figures": summary,
        "detail": last,
        "logs_read_by_ompl": read_back,
    });
    let file = dir.join("results.json");
    std::fs::write(&file, serde_json::to_string_pretty(&results)?)
        .with_context(|| format!("cannot write {}", file.display()))?;
    println!(
        "(results: {}; OMPL benchmark logs: {}/linkwork_*.log)",
        file.display(),
        dir.display()
    );
    println!("load after: {}", super::load_average());
    Ok(())
}

fn read(path: &str) -> Result<Value> {
    let text = std::fs::read_to_string(path).with_context(|| format!("cannot read {path}"))?;
    serde_json::from_str(&text).with_context(|| format!("{path} is not JSON"))
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

fn num(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or(f64::NAN)
}

/// One round's figures from linkwork's two runs and OMPL's: times in ms, medians over seeds.
fn figures(before: &Value, after: &Value, ompl: &Value, seeds: usize) -> Result<(Figures, Value)> {
    let mut f = Figures::new();
    let records = |v: &Value| v.as_array().cloned().unwrap_or_default();
    let (before, after) = (records(before), records(after));
    let o = ompl["records"].as_array().cloned().unwrap_or_default();
    let call = num(ompl, "call_cost_s");
    f.insert("call_cost_ns".into(), call * 1e9);
    for problem in PROBLEMS {
        for variant in VARIANTS {
            let times = |rs: &[Value]| -> Vec<f64> {
                rs.iter()
                    .filter(|r| r["problem"] == problem && r["variant"] == variant)
                    .map(|r| num(r, "time_s") * 1e3)
                    .collect()
            };
            let (a, b) = (times(&before), times(&after));
            if a.len() != seeds || b.len() != seeds {
                bail!(
                    "linkwork's bench reported {} and {} runs of {problem}/{variant}, not {seeds}",
                    a.len(),
                    b.len()
                );
            }
            let total: f64 = a.iter().chain(&b).sum();
            f.insert(format!("{problem}/linkwork_{variant}_ms"), 0.5 * (median(a) + median(b)));
            f.insert(format!("{problem}/linkwork_{variant}_mean_ms"), total / (2 * seeds) as f64);

            let solved = before
                .iter()
                .filter(|r| {
                    r["problem"] == problem && r["variant"] == variant && r["solved"] == true
                })
                .count();
            f.insert(format!("{problem}/linkwork_{variant}_solved"), solved as f64);
            let checks: Vec<f64> = before
                .iter()
                .filter(|r| r["problem"] == problem && r["variant"] == variant)
                .map(|r| num(r, "checks"))
                .collect();
            f.insert(format!("{problem}/linkwork_{variant}_total_checks"), checks.iter().sum());
            f.insert(format!("{problem}/linkwork_{variant}_checks"), median(checks));
        }
        let rs: Vec<&Value> = o.iter().filter(|r| r["problem"] == problem).collect();
        if rs.len() != seeds {
            bail!("OMPL reported {} runs of {problem}, not {seeds}", rs.len());
        }
        let m = |g: &dyn Fn(&Value) -> f64| median(rs.iter().map(|r| g(r)).collect());
        let solved: Vec<&&Value> = rs.iter().filter(|r| r["solved"] == true).collect();
        f.insert(format!("{problem}/ompl_solved"), solved.len() as f64);
        f.insert(
            format!("{problem}/ompl_deterministic"),
            solved.iter().filter(|r| r["deterministic"] == true).count() as f64,
        );
        f.insert(
            format!("{problem}/ompl_simplified_valid"),
            solved.iter().filter(|r| r["simplified_valid"] == true).count() as f64,
        );
        f.insert(format!("{problem}/ompl_plan_ms"), m(&|r| num(r, "plan_s") * 1e3));
        f.insert(format!("{problem}/ompl_wall_ms"), m(&|r| num(r, "wall_s") * 1e3));
        f.insert(format!("{problem}/ompl_cpu_ms"), m(&|r| num(r, "cpu_s") * 1e3));
        f.insert(format!("{problem}/ompl_checks"), m(&|r| num(r, "checks")));
        // Means and totals too: a planner whose solve times are bimodal (a few samples, or
        // thousands) can have medians that differ by far more than the work does.
        let total = |g: &dyn Fn(&Value) -> f64| rs.iter().map(|r| g(r)).sum::<f64>();
        f.insert(
            format!("{problem}/ompl_mean_ms"),
            total(&|r| num(r, "plan_s")) * 1e3 / seeds as f64,
        );
        f.insert(format!("{problem}/ompl_total_checks"), total(&|r| num(r, "checks")));
        f.insert(
            format!("{problem}/ompl_checker_share"),
            m(&|r| num(r, "checker_s") / num(r, "instrumented_plan_s")),
        );
        // The shares come from the instrumented run of the same seed (the same calls) and are
        // applied to the plain run's time, so that a busier phase of the machine during one of
        // the two runs does not make a difference of times from different runs negative.
        let body = |r: &Value| num(r, "checker_s") / num(r, "instrumented_plan_s");
        let calls = |r: &Value| num(r, "checks") * call / num(r, "instrumented_plan_s");
        f.insert(format!("{problem}/ompl_call_share"), m(&calls));
        f.insert(
            format!("{problem}/ompl_minus_checker_ms"),
            m(&|r| num(r, "plan_s") * (1.0 - body(r)).max(0.0) * 1e3),
        );
        f.insert(
            format!("{problem}/ompl_free_checker_ms"),
            m(&|r| num(r, "plan_s") * (1.0 - body(r) - calls(r)).max(0.0) * 1e3),
        );
        // With simplification: solve + simplify of the solved seeds (an unsolved seed has nothing
        // to simplify, its time is the plan's).
        f.insert(
            format!("{problem}/ompl_simplified_ms"),
            m(&|r| (num(r, "plan_s") + r["simplify_s"].as_f64().unwrap_or(0.0)) * 1e3),
        );
        let lw = f[&format!("{problem}/linkwork_discretized_ms")];
        let lws = f[&format!("{problem}/linkwork_discretized_simplified_ms")];
        let speedup = f[&format!("{problem}/ompl_plan_ms")] / lw;
        f.insert(format!("{problem}/speedup"), speedup);
        f.insert(
            format!("{problem}/speedup_mean"),
            f[&format!("{problem}/ompl_mean_ms")]
                / f[&format!("{problem}/linkwork_discretized_mean_ms")],
        );
        // Time per state checked (all of a planner's time over all of its checks): the speed-up
        // for the same amount of search.
        f.insert(
            format!("{problem}/speedup_per_check"),
            (f[&format!("{problem}/ompl_mean_ms")] / f[&format!("{problem}/ompl_total_checks")])
                / (f[&format!("{problem}/linkwork_discretized_mean_ms")]
                    / f[&format!("{problem}/linkwork_discretized_total_checks")]),
        );
        f.insert(
            format!("{problem}/speedup_minus_checker"),
            f[&format!("{problem}/ompl_minus_checker_ms")] / lw,
        );
        f.insert(
            format!("{problem}/speedup_free_checker"),
            f[&format!("{problem}/ompl_free_checker_ms")] / lw,
        );
        f.insert(
            format!("{problem}/speedup_simplified"),
            f[&format!("{problem}/ompl_simplified_ms")] / lws,
        );
    }
    let detail = json!({
        "ompl_version": ompl["ompl_version"],
        "python": ompl["python"],
        "call_cost_s": call,
        "cpp_isvalid_from_python_s": ompl["cpp_isvalid_from_python_s"],
    });
    Ok((f, detail))
}

fn median_of_rounds(rounds: &[Figures]) -> Figures {
    let mut out = Figures::new();
    if let Some(first) = rounds.first() {
        for key in first.keys() {
            out.insert(
                key.clone(),
                median(rounds.iter().filter_map(|r| r.get(key).copied()).collect()),
            );
        }
    }
    out
}

/// The logs OMPL's reader stored: every linkwork experiment with its four planners and `seeds`
/// runs each, and OMPL's own reference log with its 2 runs.
fn check_read_back(experiments: &Value, seeds: usize) -> Result<()> {
    let list = experiments.as_array().context("check-logs: not a list")?;
    if list.len() != PROBLEMS.len() + 1 {
        bail!("OMPL's reader stored {} experiments, expected {}", list.len(), PROBLEMS.len() + 1);
    }
    for (e, problem) in list.iter().zip(PROBLEMS) {
        if e["experiment"] != problem {
            bail!("OMPL's reader named experiment {} where {problem} was written", e["experiment"]);
        }
        let planners = e["planners"].as_object().context("no planners")?;
        if planners.len() != VARIANTS.len() {
            bail!(
                "{problem}: OMPL's reader found {} planners, expected {}",
                planners.len(),
                VARIANTS.len()
            );
        }
        for (name, p) in planners {
            if p["runs"].as_u64() != Some(seeds as u64) {
                bail!("{problem}/{name}: OMPL's reader found {} runs, expected {seeds}", p["runs"]);
            }
        }
    }
    let reference = &list[PROBLEMS.len()];
    let runs = reference["planners"]["geometric_RRTConnect"]["runs"].as_u64();
    if runs != Some(2) {
        bail!("OMPL's own log read back with {runs:?} runs of geometric_RRTConnect, expected 2");
    }
    println!(
        "OMPL's readBenchmarkLog read linkwork's {} logs ({} planners x {seeds} runs each, version \"{}\") and OMPL's own reference log",
        PROBLEMS.len(),
        VARIANTS.len(),
        list[0]["version"].as_str().unwrap_or("?")
    );
    Ok(())
}

fn print_table(f: &Figures, detail: &Value, seeds: usize, rounds: usize) {
    let g = |k: String| f.get(&k).copied().unwrap_or(f64::NAN);
    println!(
        "\nplanning: RRT-Connect, medians over seeds 1..={seeds}, ms per solve (no simplification unless marked)"
    );
    println!(
        "{:<15} {:>9} {:>9} {:>9} {:>8} {:>8} {:>8} {:>9} {:>9} {:>8} {:>9} {:>8}",
        "problem",
        "linkwork",
        "lw exact",
        "OMPL",
        "OMPL cpu",
        "py share",
        "call shr",
        "OMPL-py",
        "OMPL~C++",
        "speedup",
        "vs OMPL-py",
        "vs ~C++"
    );
    for p in PROBLEMS {
        println!(
            "{:<15} {:>9.3} {:>9.3} {:>9.2} {:>8.2} {:>7.0}% {:>7.0}% {:>9.2} {:>9.2} {:>7.1}x {:>8.1}x {:>7.1}x",
            p,
            g(format!("{p}/linkwork_discretized_ms")),
            g(format!("{p}/linkwork_exact_ms")),
            g(format!("{p}/ompl_plan_ms")),
            g(format!("{p}/ompl_cpu_ms")),
            100.0 * g(format!("{p}/ompl_checker_share")),
            100.0 * g(format!("{p}/ompl_call_share")),
            g(format!("{p}/ompl_minus_checker_ms")),
            g(format!("{p}/ompl_free_checker_ms")),
            g(format!("{p}/speedup")),
            g(format!("{p}/speedup_minus_checker")),
            g(format!("{p}/speedup_free_checker")),
        );
    }
    println!(
        "\nwith simplification (linkwork: shortcutting + vertex reduction + re-check; OMPL: simplifySolution())"
    );
    println!(
        "{:<15} {:>12} {:>12} {:>12} {:>10}",
        "problem", "linkwork", "lw exact", "OMPL", "speed-up"
    );
    for p in PROBLEMS {
        println!(
            "{:<15} {:>12.3} {:>12.3} {:>12.2} {:>9.1}x",
            p,
            g(format!("{p}/linkwork_discretized_simplified_ms")),
            g(format!("{p}/linkwork_exact_simplified_ms")),
            g(format!("{p}/ompl_simplified_ms")),
            g(format!("{p}/speedup_simplified")),
        );
    }
    println!(
        "\n{:<15} {:>10} {:>10} {:>12} {:>12} {:>14} {:>12}",
        "problem",
        "lw solved",
        "OMPL solved",
        "lw checks",
        "OMPL checks",
        "OMPL same path",
        "OMPL simp ok"
    );
    for p in PROBLEMS {
        println!(
            "{:<15} {:>10} {:>10} {:>12.0} {:>12.0} {:>14} {:>12}",
            p,
            g(format!("{p}/linkwork_discretized_solved")),
            g(format!("{p}/ompl_solved")),
            g(format!("{p}/linkwork_discretized_checks")),
            g(format!("{p}/ompl_checks")),
            g(format!("{p}/ompl_deterministic")),
            g(format!("{p}/ompl_simplified_valid")),
        );
    }
    println!(
        "\n{:<15} {:>12} {:>12} {:>12} {:>16} {:>16}",
        "problem", "lw mean ms", "OMPL mean", "speedup", "checks OMPL/lw", "speedup/check"
    );
    for p in PROBLEMS {
        println!(
            "{:<15} {:>12.3} {:>12.2} {:>11.1}x {:>16.2} {:>15.1}x",
            p,
            g(format!("{p}/linkwork_discretized_mean_ms")),
            g(format!("{p}/ompl_mean_ms")),
            g(format!("{p}/speedup_mean")),
            g(format!("{p}/ompl_total_checks"))
                / g(format!("{p}/linkwork_discretized_total_checks")),
            g(format!("{p}/speedup_per_check")),
        );
    }
    let met = PROBLEMS.iter().all(|p| g(format!("{p}/speedup")) >= ACCEPTANCE);
    println!(
        "(OMPL {} via Python {}; {rounds} round(s); speedup = OMPL / linkwork (wall times; OMPL cpu = the \
         CPU time of OMPL's thread, for the machine's load), both checking motions every 0.002 x the diagonal; py share = the Python checker \
         body's share of OMPL's planning time; call shr = the share of calling Python from C++ \
         ({:.0} ns a call); OMPL-py = OMPL less the body; OMPL~C++ = less both; \
         issue 17's >= {ACCEPTANCE}x: {})",
        detail["ompl_version"].as_str().unwrap_or("?"),
        detail["python"].as_str().unwrap_or("?"),
        g("call_cost_ns".into()),
        if met { "met" } else { "NOT met" }
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two seeds per problem: linkwork's discretized solves take 1 and 3 ms (before) and 3 and 5
    /// ms (after), OMPL's 100 and 300 ms with half of it in the checker body, in 1000 checks.
    fn inputs() -> (Value, Value, Value) {
        let mut before = Vec::new();
        let mut after = Vec::new();
        let mut ompl = Vec::new();
        for problem in PROBLEMS {
            for variant in VARIANTS {
                for (seed, (b, a)) in [(1, (1e-3, 3e-3)), (2, (3e-3, 5e-3))] {
                    let r = |t: f64| {
                        json!({"problem": problem, "variant": variant, "seed": seed,
                               "solved": true, "time_s": t, "checks": 100.0})
                    };
                    before.push(r(b));
                    after.push(r(a));
                }
            }
            for (seed, t) in [(1, 0.1), (2, 0.3)] {
                ompl.push(json!({"problem": problem, "seed": seed, "solved": true,
                    "deterministic": true, "simplified_valid": true, "plan_s": t, "wall_s": t,
                    "cpu_s": t, "instrumented_plan_s": t, "checker_s": 0.5 * t,
                    "checks": 1000.0, "simplify_s": 0.01}));
            }
        }
        let ompl = json!({"records": ompl, "call_cost_s": 1e-5, "ompl_version": "2.0.1"});
        (Value::from(before), Value::from(after), ompl)
    }

    #[test]
    fn the_figures_are_medians_means_and_ratios() {
        let (before, after, ompl) = inputs();
        let (f, detail) = figures(&before, &after, &ompl, 2).unwrap();
        let close = |k: &str, v: f64| {
            let got = f[&format!("narrow_passage/{k}")];
            assert!((got - v).abs() < 1e-9 * v.abs().max(1.0), "{k}: {got} != {v}");
        };
        // The mean of the two medians (2 and 4 ms); OMPL's median 200 ms.
        close("linkwork_discretized_ms", 3.0);
        close("linkwork_discretized_mean_ms", 3.0);
        close("ompl_plan_ms", 200.0);
        close("speedup", 200.0 / 3.0);
        close("ompl_checker_share", 0.5);
        close("ompl_minus_checker_ms", 100.0);
        // 1000 calls of 10 µs: 10 ms of a 100 ms solve, 10 of a 300 ms one.
        close("ompl_free_checker_ms", 0.5 * ((0.5 - 0.1) * 100.0 + (0.5 - 0.01 / 0.3) * 300.0));
        close("speedup_per_check", (200.0 / 1000.0) / (3.0 / 100.0));
        close("ompl_simplified_ms", 210.0);
        close("ompl_solved", 2.0);
        assert_eq!(detail["ompl_version"], "2.0.1");
        // A missing run is an error, not a median of fewer seeds.
        assert!(figures(&before, &after, &ompl, 3).is_err());
    }

    #[test]
    fn the_read_back_check_counts_experiments_planners_and_runs() {
        let planners: serde_json::Map<String, Value> =
            VARIANTS.iter().map(|v| ((*v).to_owned(), json!({"runs": 5}))).collect();
        let mut list: Vec<Value> = PROBLEMS
            .iter()
            .map(|p| json!({"experiment": p, "version": "linkwork 0.1.0", "planners": planners}))
            .collect();
        list.push(json!({"experiment": "x", "planners": {"geometric_RRTConnect": {"runs": 2}}}));
        assert!(check_read_back(&Value::from(list.clone()), 5).is_ok());
        assert!(check_read_back(&Value::from(list.clone()), 6).is_err());
        list.remove(1);
        assert!(check_read_back(&Value::from(list), 5).is_err());
    }
}
