//! fuzzylite's own example `.fis` and `.fcl` files (Debian package `fuzzylite`,
//! `/usr/share/doc/fuzzylite/examples/`), read by `fuzzy::fis` / `fuzzy::fcl` and compared with fuzzylite
//! itself: the engine must equal the FLL import of fuzzylite's conversion, and the outputs fuzzylite's on a
//! grid (sampled mode, 1e-9). Needs the `fuzzylite` binary, so it is ignored by default:
//! `cargo test -p fuzzy --release --test fuzzylite_examples -- --ignored --nocapture` prints the count
//! (`FUZZYLITE_EXAMPLES=DIR` reads the files under DIR instead). Sampled mode must agree within 1e-9,
//! exact mode within one sampling step for centroids and bisectors.

mod support;

use std::path::{Path, PathBuf};
use std::process::Command;

use fuzzy::engine::{Engine, IntegralMode};
use fuzzy::fll::{BadRules, EngineImportOptions};

const EXAMPLES: &str = "/usr/share/doc/fuzzylite/examples";

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            files(&p, out);
        } else if matches!(p.extension().and_then(|x| x.to_str()), Some("fis" | "fcl")) {
            out.push(p);
        }
    }
}

fn fuzzylite(args: &[&str]) -> Option<String> {
    let out = Command::new("fuzzylite").args(args).output().ok()?;
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    (out.status.success() && !text.contains("error]")).then_some(text)
}

fn import(path: &Path, text: &str, options: EngineImportOptions) -> Result<Engine, String> {
    let r = if path.extension().is_some_and(|x| x == "fis") {
        fuzzy::fis::import_with(text, options)
    } else {
        fuzzy::fcl::import_with(text, options)
    };
    r.map_err(|e| e.to_string())
}

/// `Ok(note)` when the file imports, equals fuzzylite's conversion and reproduces its grid.
fn check(path: &Path) -> Result<String, String> {
    let p = path.to_str().expect("utf-8 path");
    let format = path.extension().and_then(|x| x.to_str()).expect("ext");
    let text = std::fs::read_to_string(path).map_err(|e| e.to_string())?;
    let mut options = EngineImportOptions {
        mode: IntegralMode::Sampled,
        bad_rules: BadRules::Error,
    };
    let mut note = String::new();
    let engine = match import(path, &text, options) {
        Ok(e) => e,
        Err(first) => {
            options.bad_rules = BadRules::Skip;
            note = format!(" (BadRules::Skip; by default: {first})");
            import(path, &text, options)?
        }
    };
    let fll = fuzzylite(&["-i", p, "-if", format, "-of", "fll", "-decimals", "17"])
        .ok_or("fuzzylite cannot convert it")?;
    let converted = fuzzy::fll::import_with(&fll, options).map_err(|e| format!("FLL: {e}"))?;
    let differs = (converted != engine).then(|| first_difference(&engine, &converted));
    let values = match engine.inputs().len() {
        1 => "101",
        2 => "21",
        3 => "9",
        4 => "6",
        _ => "4",
    };
    let fld = fuzzylite(&[
        "-i",
        p,
        "-if",
        format,
        "-of",
        "fld",
        "-values",
        values,
        "-scope",
        "EachVariable",
        "-decimals",
        "12",
    ])
    .ok_or("fuzzylite cannot evaluate it")?;
    compare(&engine, &fld)?;
    let exact = import(
        path,
        &text,
        EngineImportOptions {
            mode: IntegralMode::Exact,
            ..options
        },
    )?;
    compare(&exact, &fld).map_err(|e| format!("exact mode: {e}"))?;
    match differs {
        Some(d) => Err(format!(
            "reproduces fuzzylite, but differs from the FLL import of its conversion: {d}"
        )),
        None => Ok(note),
    }
}

fn first_difference(a: &Engine, b: &Engine) -> String {
    let pairs = [
        (format!("{:?}", a.name()), format!("{:?}", b.name())),
        (format!("{:?}", a.inputs()), format!("{:?}", b.inputs())),
        (format!("{:?}", a.outputs()), format!("{:?}", b.outputs())),
        (format!("{:?}", a.blocks()), format!("{:?}", b.blocks())),
    ];
    for (x, y) in pairs {
        if x != y {
            let at = x.chars().zip(y.chars()).take_while(|(p, q)| p == q).count();
            let from = at.saturating_sub(80);
            let show = |s: &str| s.chars().skip(from).take(200).collect::<String>();
            return format!("\n  direct:    {}\n  converted: {}", show(&x), show(&y));
        }
    }
    "in derived tables".into()
}

fn compare(engine: &Engine, fld: &str) -> Result<(), String> {
    let n = engine.inputs().len();
    let mut state = engine.new_state();
    let mut out = vec![None; engine.outputs().len()];
    for (r, line) in fld
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .enumerate()
    {
        let row: Vec<f64> = line
            .split_whitespace()
            .map(|v| v.parse().unwrap_or(f64::NAN))
            .collect();
        engine
            .process(&row[..n], &mut state, &mut out)
            .map_err(|e| e.to_string())?;
        for (o, got) in out.iter().enumerate() {
            let want = row[n + o];
            let var = &engine.outputs()[o];
            let step = support::sampling_step(engine.mode(), var);
            let ok = support::reproduces(*got, want, step);
            if !ok {
                return Err(format!("row {r} output {o}: {got:?}, fuzzylite {want}"));
            }
        }
    }
    Ok(())
}

#[test]
#[ignore = "needs fuzzylite 6 and its examples installed"]
fn fuzzylite_examples_import_and_reproduce() {
    let root = std::env::var("FUZZYLITE_EXAMPLES").unwrap_or_else(|_| EXAMPLES.to_owned());
    let mut all = Vec::new();
    files(Path::new(&root), &mut all);
    all.sort();
    assert!(!all.is_empty(), "no examples under {root}");
    let mut good = 0;
    for path in &all {
        let name = path.strip_prefix(&root).unwrap_or(path).display();
        match check(path) {
            Ok(note) => {
                good += 1;
                println!("ok   {name}{note}");
            }
            Err(e) => println!("FAIL {name}: {e}"),
        }
    }
    println!("{good} of {} examples import and reproduce", all.len());
}

/// Every `.fll` example that fuzzylite ships with its dataset (`ENGINE.fld` beside it), read by the front
/// door `fuzzy::fll::import_with` in sampled mode and compared row by row with the outputs Debian's
/// fuzzylite 6.0 computes on the dataset's inputs (`fuzzylite -i ENGINE.fll -d ENGINE.fld -of fld`; the
/// shipped datasets were written by other builds, a few 1e-9 apart).
/// `FUZZYLITE_EXAMPLES=DIR` reads another folder, such as the `examples/` of fuzzylite's 6.0 sources, whose
/// 39 engines with datasets include `takagi-sugeno/matlab/juggler.fll` (a zero-width output range and
/// repeated term names, both taken as fuzzylite takes them):
/// `FUZZYLITE_EXAMPLES=DIR cargo test -p fuzzy --release --test fuzzylite_examples -- --ignored --nocapture`.
#[test]
#[ignore = "needs fuzzylite's examples installed"]
fn fll_examples_with_datasets_reproduce_fuzzylite() {
    fn fll_files(dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                fll_files(&p, out);
            } else if p.extension().is_some_and(|x| x == "fll") && p.with_extension("fld").exists()
            {
                out.push(p);
            }
        }
    }
    let root = std::env::var("FUZZYLITE_EXAMPLES").unwrap_or_else(|_| EXAMPLES.to_owned());
    let mut all = Vec::new();
    fll_files(Path::new(&root), &mut all);
    all.sort();
    assert!(
        !all.is_empty(),
        "no .fll examples with datasets under {root}"
    );
    let mut failed = Vec::new();
    for path in &all {
        let name = path
            .strip_prefix(&root)
            .unwrap_or(path)
            .display()
            .to_string();
        let text = std::fs::read_to_string(path).expect("readable example");
        let p = path.to_str().expect("utf-8 path");
        let dataset = path.with_extension("fld");
        let d = dataset.to_str().expect("utf-8 path");
        let Some(fld) = fuzzylite(&["-i", p, "-d", d, "-of", "fld", "-decimals", "12"]) else {
            println!("FAIL {name}: fuzzylite cannot evaluate it");
            failed.push(name);
            continue;
        };
        // fuzzylite logs its warnings (obsolete keys such as `accumulation:`) on the same stream.
        let fld: String = fld
            .lines()
            .filter(|l| !l.starts_with(" ("))
            .map(|l| format!("{l}\n"))
            .collect();
        let options = EngineImportOptions {
            mode: IntegralMode::Sampled,
            bad_rules: BadRules::Error,
        };
        let result = fuzzy::fll::import_with(&text, options)
            .map_err(|e| e.to_string())
            .and_then(|engine| compare(&engine, &fld));
        match result {
            Ok(()) => println!("ok   {name}"),
            Err(e) => {
                println!("FAIL {name}: {e}");
                failed.push(name);
            }
        }
    }
    println!(
        "{} of {} engines with datasets reproduce fuzzylite",
        all.len() - failed.len(),
        all.len()
    );
    assert!(failed.is_empty(), "not reproduced: {failed:?}");
}
