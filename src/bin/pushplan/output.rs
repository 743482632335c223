//! Output helpers shared by the commands: stdout that ends the program quietly on a
//! closed pipe, the output-file writer with `anyhow` context, and number formats.

use std::io::Write;
use std::path::Path;

use pushplan::error::{MechanicsError, PlanError};

/// Standard output for every command's printing. A write that finds the pipe closed
/// (`pushplan ... | head -1`) ends the program at once with exit status 0 and no message,
/// as ripgrep does: the reader has all it wanted. Other write errors are returned.
pub struct Stdout(std::io::StdoutLock<'static>);

/// The locked standard output ([`Stdout`]).
pub fn stdout() -> Stdout {
    Stdout(std::io::stdout().lock())
}

fn quiet_on_broken_pipe<T>(r: std::io::Result<T>) -> std::io::Result<T> {
    match r {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        r => r,
    }
}

impl Write for Stdout {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        quiet_on_broken_pipe(self.0.write(buf))
    }

    fn flush(&mut self) -> std::io::Result<()> {
        quiet_on_broken_pipe(self.0.flush())
    }
}

/// Writes one line to standard error, ignoring a failure (a closed stderr must not turn a
/// warning into a panic, as `eprintln!` would).
pub fn warn_line(line: std::fmt::Arguments<'_>) {
    let _ = writeln!(std::io::stderr(), "{line}");
}

/// Whether an output flag's value is `-`, standard output.
pub fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// Writes `bytes` to the output path `path` given with `flag` (`-o`, `--svg`): `-` is
/// standard output; a missing path or regular file is replaced atomically; a symlink,
/// device or FIFO is written through; a directory is an error
/// ([`pushplan::fsutil::write_output`]).
pub fn write_output(path: &Path, bytes: &[u8], flag: &str) -> anyhow::Result<()> {
    use anyhow::Context;
    if is_stdout(path) {
        let mut out = stdout();
        return out
            .write_all(bytes)
            .and_then(|()| out.flush())
            .context("writing to stdout");
    }
    pushplan::fsutil::write_output(path, bytes)
        .with_context(|| format!("{flag} {}: writing the file", path.display()))
}

/// Refuses an output that is one of the inputs (`pushplan plan push p.ron -o p.ron` would
/// replace the part with its plan), or two outputs that are the same file
/// ([`pushplan::fsutil::same_file`]: through links too).
pub fn check_outputs_apart(
    inputs: &[(&str, &Path)],
    outputs: &[(&str, Option<&Path>)],
) -> anyhow::Result<()> {
    let outs: Vec<(&str, &Path)> = outputs
        .iter()
        .filter_map(|&(flag, p)| p.filter(|p| !is_stdout(p)).map(|p| (flag, p)))
        .collect();
    for (i, &(flag, out)) in outs.iter().enumerate() {
        for &(what, input) in inputs {
            if pushplan::fsutil::same_file(out, input) {
                anyhow::bail!(
                    "{flag} {}: that is the {what} {} (the output would replace it); write \
                     elsewhere",
                    out.display(),
                    input.display()
                );
            }
        }
        for &(other, o) in &outs[..i] {
            if pushplan::fsutil::same_file(out, o) || out == o {
                anyhow::bail!(
                    "{other} and {flag} both write {}; give them different files",
                    out.display()
                );
            }
        }
    }
    Ok(())
}

/// Refuses two outputs meant for standard output: `--json` (or the table) and an output
/// flag given `-`.
pub fn check_one_stdout(json: bool, outputs: &[(&str, Option<&Path>)]) -> anyhow::Result<()> {
    let to_stdout: Vec<&str> = outputs
        .iter()
        .filter(|(_, p)| p.is_some_and(is_stdout))
        .map(|(flag, _)| *flag)
        .collect();
    if to_stdout.len() > 1 {
        anyhow::bail!("{} cannot all write to stdout (-)", to_stdout.join(" and "));
    }
    if json {
        if let Some(flag) = to_stdout.first() {
            anyhow::bail!("--json and {flag} - both write to stdout; give {flag} a file name");
        }
    }
    Ok(())
}

/// Prints `report` as JSON ([`pushplan::report::JsonReport::to_json`]) and a newline.
pub fn print_json(
    out: &mut impl Write,
    report: &impl pushplan::report::JsonReport,
) -> std::io::Result<()> {
    let text = report.to_json()?;
    writeln!(out, "{text}")?;
    out.flush()
}

/// Formats a margin in degrees, or `—` when absent.
pub fn opt_deg(x: Option<f64>) -> String {
    match x {
        Some(v) => format!("{v:.3}"),
        None => "—".into(),
    }
}

/// Formats degrees with 3 decimals, without a `-0.000` for values that round to zero.
pub fn deg3(x: f64) -> String {
    let s = format!("{x:.3}");
    if s == "-0.000" {
        "0.000".into()
    } else {
        s
    }
}

/// A guaranteed distance for a table: `unbounded` where no finite distance is guaranteed.
pub fn distance_text(d: f64) -> String {
    if d.is_finite() {
        format!("{d:.4}")
    } else {
        "unbounded".to_string()
    }
}

/// The names of [`MechanicsError::InvalidParameter`] whose value is an angle in radians.
const ANGLE_PARAMETERS: [&str; 6] = [
    "edge angle",
    "fence angle",
    "from/to angles",
    "orientation",
    "orientation interval",
    "to angle",
];

/// `e`'s message with an angle's value in degrees (the library's are radians).
pub fn mechanics_message(e: &MechanicsError) -> String {
    match e {
        MechanicsError::InvalidParameter {
            name,
            requirement,
            value,
        } if ANGLE_PARAMETERS.contains(name) => {
            format!(
                "{name} must be {requirement}, got {:.6}°",
                value.to_degrees()
            )
        }
        other => other.to_string(),
    }
}

/// `e` as an error whose message quotes angles in degrees, with `context` (the flags or
/// input that led there) in front. An error about an angle is formatted, not chained, so
/// its cause is not printed twice; any other keeps its chain of causes.
pub fn in_degrees(e: pushplan::Error, context: impl std::fmt::Display) -> anyhow::Error {
    match &e {
        pushplan::Error::Mechanics(m) => anyhow::anyhow!("{context}: {}", mechanics_message(m)),
        pushplan::Error::Plan(
            p @ (PlanError::Distance { .. } | PlanError::InvalidDistance { .. }),
        ) => anyhow::anyhow!("{context}: {}", plan_message(p)),
        _ => anyhow::Error::new(e).context(context.to_string()),
    }
}

/// `e`'s message with the start direction `ψ` of a step distance in degrees.
pub fn plan_message(e: &PlanError) -> String {
    match e {
        PlanError::InvalidDistance { psi, value } => format!(
            "guaranteed distance for a start at ψ = {:.6}° (part frame) must be >= 0 (or \
             +inf), got {value}",
            psi.to_degrees()
        ),
        PlanError::Distance { psi, source } => format!(
            "no guaranteed distance for a start at ψ = {:.6}° (part frame): {}",
            psi.to_degrees(),
            mechanics_message(source)
        ),
        other => other.to_string(),
    }
}

/// The exit status of a check whose report has been printed: 0 when `ok`, 1 when not; a
/// closed stdout (a broken pipe) is no error, any other write error is.
pub fn verdict_exit(
    printed: std::io::Result<()>,
    ok: bool,
) -> anyhow::Result<std::process::ExitCode> {
    match printed {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {}
        Err(e) => return Err(anyhow::Error::new(e).context("writing to stdout")),
        Ok(()) => {}
    }
    Ok(if ok {
        std::process::ExitCode::SUCCESS
    } else {
        std::process::ExitCode::from(1)
    })
}

/// `s` for a terminal: control characters (escape codes, NUL, newlines, tabs) written as
/// Rust escapes (`\u{1b}`, `\u{0}`, `\n`), everything else as is. Part names and units come
/// from files, and a name holding an escape code must not drive the terminal.
pub fn shown(s: &str) -> std::borrow::Cow<'_, str> {
    if !s.chars().any(char::is_control) {
        return std::borrow::Cow::Borrowed(s);
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    std::borrow::Cow::Owned(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn control_characters_are_shown_escaped() {
        assert_eq!(shown("plate-1"), "plate-1");
        assert_eq!(shown("a\u{1b}[31mb\nc\0"), "a\\u{1b}[31mb\\nc\\u{0}");
        assert_eq!(shown("größe µm"), "größe µm");
    }

    #[test]
    fn a_step_distance_error_quotes_degrees_and_its_cause_once() {
        let e = pushplan::Error::Plan(PlanError::Distance {
            psi: std::f64::consts::PI,
            source: MechanicsError::InvalidParameter {
                name: "orientation",
                requirement: "not at an unstable equilibrium",
                value: std::f64::consts::FRAC_PI_2,
            },
        });
        let text = format!(
            "{:#}",
            in_degrees(e, "planning c.ron with --start-margin 1°")
        );
        assert_eq!(
            text,
            "planning c.ron with --start-margin 1°: no guaranteed distance for a start at ψ = \
             180.000000° (part frame): orientation must be not at an unstable equilibrium, got \
             90.000000°"
        );
    }

    #[test]
    fn an_invalid_distance_quotes_degrees() {
        let e = PlanError::InvalidDistance {
            psi: std::f64::consts::FRAC_PI_4,
            value: -1.0,
        };
        assert_eq!(
            plan_message(&e),
            "guaranteed distance for a start at ψ = 45.000000° (part frame) must be >= 0 (or \
             +inf), got -1"
        );
    }
}
