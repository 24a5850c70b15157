//! A graded cloud's rule as text (`--graded`, and a planar case file's `[particles.graded]`
//! written as that text, which a checkpoint stores):
//!
//! ```text
//! coarsest=S[,ratio=R][,seed=N][,iterations=K];REGION=S;REGION=S…
//! ```
//!
//! with each REGION one of `disc:CX,CY,R`, `rectangle:X0,Y0,X1,Y1`,
//! `polygon:X1,Y1,X2,Y2,X3,Y3[,…]` and `shore:DEPTH,HEIGHT[,LEVEL]` (still water shallower
//! than DEPTH or ground up to HEIGHT above LEVEL, the run's initial level unless given), and
//! S its spacing in metres. Numbers are decimals; a cloud is geometry, laid in f64.
//!
//! On the line (`--graded` on a line case) the regions are intervals:
//!
//! ```text
//! coarsest=S[,ratio=R];interval:LO,HI=S;…
//! ```

use crate::error::CliError;
use wbsph::sph::plane::{GradingRule, Refinement, RefinementRegion};

/// Parses `text` into a rule; `level` is the shore's still level where the text gives none.
pub fn parse_grading(text: &str, level: f64) -> Result<GradingRule, CliError> {
    let fail = |m: String| CliError::option("graded", text, &m);
    let mut parts = text.split(';').map(str::trim);
    let head = parts.next().unwrap_or("");
    let mut rule = GradingRule::new(f64::NAN, Vec::new());
    for (key, value) in key_values(head, &fail)? {
        let number = || number(value).map_err(|m| fail(format!("{key} = `{value}`: {m}")));
        match key {
            "coarsest" => rule.coarsest = number()?,
            "ratio" => rule.ratio = number()?,
            "seed" => {
                rule.seed = value
                    .trim()
                    .parse()
                    .map_err(|_| fail(format!("seed = `{value}`: expected a whole number")))?
            }
            "iterations" => {
                rule.iterations = value
                    .trim()
                    .parse()
                    .map_err(|_| fail(format!("iterations = `{value}`: expected a whole number")))?
            }
            other => {
                return Err(fail(format!(
                    "unknown key `{other}` (expected coarsest, ratio, seed, iterations)"
                )))
            }
        }
    }
    if rule.coarsest.is_nan() {
        return Err(fail("give the coarsest spacing: coarsest=S".to_owned()));
    }
    for part in parts.filter(|p| !p.is_empty()) {
        rule.regions
            .push(region(part, level).map_err(|m| fail(format!("`{part}`: {m}")))?);
    }
    Ok(rule)
}

/// Parses the line's `text` (`coarsest=S[,ratio=R];interval:LO,HI=S;…`) into a rule.
pub fn parse_line_grading(text: &str) -> Result<wbsph::sph::LineGrading, CliError> {
    let fail = |m: String| CliError::option("graded", text, &m);
    let mut parts = text.split(';').map(str::trim);
    let head = parts.next().unwrap_or("");
    let mut rule = wbsph::sph::LineGrading {
        coarsest: f64::NAN,
        regions: Vec::new(),
        ratio: 1.25,
    };
    for (key, value) in key_values(head, &fail)? {
        let value = number(value).map_err(|m| fail(format!("{key} = `{value}`: {m}")))?;
        match key {
            "coarsest" => rule.coarsest = value,
            "ratio" => rule.ratio = value,
            other => {
                return Err(fail(format!(
                    "unknown key `{other}` (expected coarsest, ratio; on the line)"
                )))
            }
        }
    }
    if rule.coarsest.is_nan() {
        return Err(fail("give the coarsest spacing: coarsest=S".to_owned()));
    }
    for part in parts.filter(|p| !p.is_empty()) {
        let interval = || -> Result<(f64, f64, f64), String> {
            let rest = (part.strip_prefix("interval:"))
                .ok_or("expected interval:LO,HI=SPACING (the line's only region)")?;
            let (bounds, spacing) = rest
                .rsplit_once('=')
                .ok_or("expected interval:LO,HI=SPACING: the spacing after `=`")?;
            let (lo, hi) = bounds.split_once(',').ok_or("expected two bounds LO,HI")?;
            let spacing = number(spacing).map_err(|m| format!("spacing: {m}"))?;
            Ok((number(lo)?, number(hi)?, spacing))
        };
        rule.regions
            .push(interval().map_err(|m| fail(format!("`{part}`: {m}")))?);
    }
    Ok(rule)
}

/// The head's `KEY=VALUE` items, the keys trimmed, in order.
fn key_values<'a>(
    head: &'a str,
    fail: &impl Fn(String) -> CliError,
) -> Result<Vec<(&'a str, &'a str)>, CliError> {
    (head.split(',').map(str::trim))
        .map(|item| {
            let (key, value) = item
                .split_once('=')
                .ok_or_else(|| fail(format!("`{item}`: expected KEY=VALUE (coarsest=S first)")))?;
            Ok((key.trim(), value))
        })
        .collect()
}

fn number(text: &str) -> Result<f64, String> {
    <f64 as wbsph::real::Real>::parse_decimal(text.trim())
        .map_err(|e| e.to_string())
        .and_then(|v| {
            if v.is_finite() {
                Ok(v)
            } else {
                Err("must be finite".to_owned())
            }
        })
}

/// One `SHAPE:NUMBERS=SPACING`.
fn region(text: &str, level: f64) -> Result<RefinementRegion, String> {
    let (shape, rest) = text
        .split_once(':')
        .ok_or("expected SHAPE:NUMBERS=SPACING (disc, rectangle, polygon, shore)")?;
    let (numbers, spacing) = rest
        .rsplit_once('=')
        .ok_or("expected SHAPE:NUMBERS=SPACING: the spacing after `=`")?;
    let spacing = number(spacing).map_err(|m| format!("spacing: {m}"))?;
    let values = (numbers.split(','))
        .map(number)
        .collect::<Result<Vec<f64>, String>>()?;
    let count = |n: &str, ok: bool| {
        if ok {
            Ok(())
        } else {
            Err(format!("{} numbers, expected {n}", values.len()))
        }
    };
    let region = match shape.trim() {
        "disc" => {
            count("CX,CY,R", values.len() == 3)?;
            Refinement::Disc {
                centre: [values[0], values[1]],
                radius: values[2],
            }
        }
        "rectangle" => {
            count("X0,Y0,X1,Y1", values.len() == 4)?;
            Refinement::Rectangle {
                lower: [values[0], values[1]],
                upper: [values[2], values[3]],
            }
        }
        "polygon" => {
            count(
                "at least three vertices X,Y",
                values.len() >= 6 && values.len() % 2 == 0,
            )?;
            Refinement::Polygon {
                vertices: values.chunks(2).map(|v| [v[0], v[1]]).collect(),
            }
        }
        "shore" => {
            count("DEPTH,HEIGHT[,LEVEL]", matches!(values.len(), 2 | 3))?;
            Refinement::Shore {
                depth: values[0],
                height: values[1],
                level: values.get(2).copied().unwrap_or(level),
            }
        }
        other => {
            return Err(format!(
                "unknown shape `{other}` (expected disc, rectangle, polygon, shore)"
            ))
        }
    };
    Ok(RefinementRegion { region, spacing })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rule_reads_back() {
        let rule = parse_grading(
            "coarsest=0.4, ratio=1.2, seed=3; disc:12.96,13.8,5=0.1; shore:0.05,0.1=0.05; \
             rectangle:0,0,1,2=0.2; polygon:0,0,1,0,0,1=0.3; shore:0.1,0,0.5=0.2",
            0.32,
        )
        .unwrap();
        assert_eq!((rule.coarsest, rule.ratio, rule.seed), (0.4, 1.2, 3));
        assert_eq!(rule.regions.len(), 5);
        assert_eq!(
            rule.regions[1].region,
            Refinement::Shore {
                depth: 0.05,
                height: 0.1,
                level: 0.32
            }
        );
        assert_eq!(rule.regions[1].spacing, 0.05);
        assert!(matches!(
            rule.regions[4].region,
            Refinement::Shore { level, .. } if level == 0.5
        ));
    }

    #[test]
    fn bad_rules_name_what_is_wrong() {
        for (text, said) in [
            ("ratio=1.2", "coarsest"),
            ("coarsest=x", "coarsest = `x`"),
            ("coarsest=0.4;disc:1,2=0.1", "2 numbers, expected CX,CY,R"),
            ("coarsest=0.4;cone:1,2,3=0.1", "unknown shape `cone`"),
            ("coarsest=0.4;disc:1,2,3", "spacing after `=`"),
            ("coarsest=0.4,size=2", "unknown key `size`"),
            ("coarsest=inf", "finite"),
        ] {
            let e = parse_grading(text, 0.0).unwrap_err().to_string();
            assert!(e.contains(said) && e.contains("graded"), "{text}: {e}");
        }
    }
}
