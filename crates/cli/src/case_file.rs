//! Case files (`wbsph run case.toml`, `wbsph check case.toml`): a TOML description of a run.
//!
//! Every number is kept as the decimal text written in the file and parsed at the run's
//! precision, so a 113-bit run sees `0.1` as 0.1 correctly rounded to 113 bits (TOML floats
//! would go through f64). Unknown keys are errors naming the key; every error names the file,
//! the line and the value. CSV tables (`x,volume`, `x,z`, `x,h,u`) are read the same way.
//!
//! ```toml
//! name = "g3"                 # optional; also: precision, scheme, kernel, weights,
//! t_end = 600                 # smoothing_ratio, flux, integrator, cfl, gravity (the
//!                             # command-line options win)
//! [domain]
//! a = 0
//! b = 25
//! [particles]
//! count = 200                 # uniform; or file = "particles.csv" (x,volume)
//! jitter = 0.3                # optional, with count: positions moved by up to 0.3 Δx;
//! seed = 7                    # with seed and volumes = "voronoi" or "random"
//! [topography]
//! profile = "bump"            # flat (level), sine-exponential (amplitude), bump (height,
//!                             # curvature, centre), step (position, left, right), parabola
//!                             # (depth, half_width, centre: Z = depth ((x − centre)²/half_width² − 1)),
//!                             # table (file: x,z)
//! [initial]                   # depths may be 0 (dry) with hr, hr2, sph-hr and sph-hr2
//! kind = "lake-at-rest"       # level (h = max(0, level − Z)); planar (level, slope, position:
//!                             # H = level + slope (x − position), h = max(0, H − Z)); constant (h, u);
//!                             # dam-break (left, right, position); table (file: x,h,u)
//! level = 2
//! [boundary]
//! left = { kind = "inflow", discharge = 4.42 }   # wall, periodic, transmissive, inflow, outflow (depth)
//! right = { kind = "outflow", depth = 2 }         # level (level = H, or file = "t,level" table);
//!                                                 # inflow with file = "t,discharge" table
//! [output]                    # optional
//! snapshot_every = 60         # seconds of simulated time: a CSV per snapshot
//! series_every = 100          # steps: a row of series.csv (t, dt, mass, momentum, max|u|, residual)
//! plots = ["profile", "series"]
//! ```

use crate::options::{RegionSpec, ShapeSpec};
use std::fmt;
use std::path::{Path, PathBuf};
use wbsph::real::Real;
use wbsph::swe::{Boundary, TimeSeries, Topography};
use wbsph_case_schema::{self as schema, BoundaryDoc, Raw, RegionDoc, SidesDoc, Spanned};

/// An error in a case file or one of its tables: file, place (line, key) and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CaseError {
    /// The file.
    pub file: PathBuf,
    /// "line 12, key `cfl`" or "line 4, column `z`".
    pub place: String,
    /// What is wrong, with the value.
    pub message: String,
}

impl fmt::Display for CaseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.place.is_empty() {
            write!(f, "{}: {}", self.file.display(), self.message)
        } else {
            write!(
                f,
                "{}: {}: {}",
                self.file.display(),
                self.place,
                self.message
            )
        }
    }
}

impl std::error::Error for CaseError {}

/// A number as decimal text, with where it came from (for errors at parse time).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Decimal {
    /// The text as written (underscores removed).
    pub text: String,
    /// "line 3, key `cfl`" or "line 7, column `z`".
    pub place: String,
}

/// A table read from a CSV file: rows of decimals.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Table {
    /// The CSV file.
    pub file: PathBuf,
    /// One row per data line, as many decimals as columns.
    pub rows: Vec<Vec<Decimal>>,
}

/// Where the particles come from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ParticleSource {
    /// `count` uniform particles.
    Uniform(usize),
    /// A table `x,volume`.
    Table(Table),
    /// A graded line (`[particles.graded]`): the coarsest spacing, the ratio, and the
    /// refined intervals (lower, upper, spacing), as written; each particle's ℓ_i is
    /// ratio · ω_i.
    Graded {
        /// The spacing away from the intervals.
        coarsest: Decimal,
        /// The largest ratio of neighbouring spacings (1.25 unless given).
        ratio: Option<Decimal>,
        /// (lower, upper, spacing) of each interval.
        regions: Vec<[Decimal; 3]>,
    },
}

/// A bottom profile.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum TopographySource {
    /// A built-in profile: name and parameters.
    Profile(String, Vec<(&'static str, Decimal)>),
    /// A table `x,z`, interpolated piecewise linearly.
    Table(Table),
}

/// The initial state.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum InitialSource {
    /// h = max(0, level − Z), u = 0.
    LakeAtRest(Decimal),
    /// A plane free surface at rest, H = level + slope (x − position), h = max(0, H − Z),
    /// u = 0 (Thacker's oscillation starts from one).
    Planar(Decimal, Decimal, Decimal),
    /// Constant h and u.
    Constant(Decimal, Decimal),
    /// Left and right depths at rest either side of a position.
    DamBreak(Decimal, Decimal, Decimal),
    /// A table `x,h,u`, interpolated piecewise linearly.
    Table(Table),
}

/// A boundary condition with its parameter as text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum BoundarySource {
    /// Wall.
    Wall,
    /// Periodic.
    Periodic,
    /// Transmissive.
    Transmissive,
    /// Imposed discharge.
    Inflow(Decimal),
    /// Imposed depth.
    Outflow(Decimal),
    /// Imposed discharge from a table `t,discharge` (a hydrograph).
    Hydrograph(Table),
    /// Imposed free-surface level: a constant or a table `t,level` (a wave maker).
    Level(SeriesSource),
}

/// A side condition as a case file writes it (a `BoundaryDoc` read by `Reader::condition`).
enum Condition<'a> {
    Wall,
    Periodic,
    Transmissive,
    Inflow(Decimal),
    /// `inflow` with `file`: a table `t,discharge`.
    Hydrograph(&'a Spanned<String>),
    Outflow(Decimal),
    Level(Decimal),
    /// `level` with `file`: a table `t,level`.
    LevelSeries(&'a Spanned<String>),
}

/// A quantity constant in time or given by a table `t,value`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SeriesSource {
    /// The same value at every time.
    Constant(Decimal),
    /// A table (t, value), linear between rows.
    Table(Table),
}

impl SeriesSource {
    /// The series at precision `T`: times increasing, every number finite.
    pub fn at<T: Real>(&self) -> Result<TimeSeries<T>, String> {
        match self {
            SeriesSource::Constant(v) => {
                TimeSeries::constant(at(v)?).map_err(|e| format!("{}: {e}", v.place))
            }
            SeriesSource::Table(table) => {
                let rows = numeric_table::<T>(table)?;
                let rows = rows.into_iter().map(|(t, mut v)| (t, v.remove(0)));
                TimeSeries::new(rows.collect())
                    .map_err(|e| format!("{}: {e}", table.file.display()))
            }
        }
    }
}

/// A validated case file: everything as text, ready to be built at any precision.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CaseFile {
    /// The file.
    pub path: PathBuf,
    /// Name (default: the file stem).
    pub name: String,
    /// Options the file sets (command-line options override them): name → value text.
    pub options: Vec<(&'static str, String)>,
    /// Gravity (default 9.81).
    pub gravity: Decimal,
    /// Domain [a, b].
    pub domain: (Decimal, Decimal),
    /// Particles.
    pub particles: ParticleSource,
    /// Bottom.
    pub topography: TopographySource,
    /// Initial state.
    pub initial: InitialSource,
    /// Boundaries (left, right).
    pub boundaries: (BoundarySource, BoundarySource),
    /// Snapshot interval in simulated seconds.
    pub snapshot_every: Option<Decimal>,
    /// Steps between rows of the time series.
    pub series_every: Option<u64>,
    /// Plots to draw: `profile`, `series`.
    pub plots: Vec<String>,
}

/// Line number (1-based) of a byte offset.
fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())]
        .bytes()
        .filter(|b| *b == b'\n')
        .count()
        + 1
}

struct Reader<'a> {
    path: &'a Path,
    text: &'a str,
}

impl Reader<'_> {
    fn error(&self, span: Option<std::ops::Range<usize>>, key: &str, message: String) -> CaseError {
        let place = match (span, key.is_empty()) {
            (Some(s), false) => format!("line {}, key `{key}`", line_of(self.text, s.start)),
            (Some(s), true) => format!("line {}", line_of(self.text, s.start)),
            (None, false) => format!("key `{key}`"),
            (None, true) => String::new(),
        };
        CaseError {
            file: self.path.to_path_buf(),
            place,
            message,
        }
    }

    /// The document `parse` reads from the file's text, or the TOML error at its line.
    fn parse<D>(&self, parse: fn(&str) -> Result<D, schema::Error>) -> Result<D, CaseError> {
        parse(self.text).map_err(|e| {
            let span = e.span();
            self.error(span, "", e.message().trim().to_owned())
        })
    }

    /// The run options a file gives, as (command-line name, text): the named strings as
    /// written, the named numbers as their decimal text (checked to be numbers), and
    /// `[particles] seed` (checked not negative).
    fn options(
        &self,
        strings: &[(&'static str, &Option<Spanned<String>>)],
        decimals: &[(&'static str, &Option<Raw>)],
        seed: &Option<Spanned<i64>>,
    ) -> Result<Vec<(&'static str, String)>, CaseError> {
        let mut options = Vec::new();
        for (key, value) in strings {
            if let Some(v) = value {
                options.push((*key, v.get_ref().clone()));
            }
        }
        for (key, value) in decimals {
            if let Some(v) = value {
                options.push((*key, self.decimal(v, &key.replace('-', "_"))?.text));
            }
        }
        if let Some(seed) = seed {
            if *seed.get_ref() < 0 {
                return Err(self.error(
                    Some(seed.span()),
                    "particles.seed",
                    format!("seed = {}: must not be negative", seed.get_ref()),
                ));
            }
            options.push(("seed", seed.get_ref().to_string()));
        }
        Ok(options)
    }

    /// The decimal text of a number (or of a string holding one).
    fn decimal(&self, raw: &Raw, key: &str) -> Result<Decimal, CaseError> {
        let span = raw.span();
        let text = match raw.get_ref() {
            schema::Value::String(s) => s.trim().to_owned(),
            schema::Value::Integer(_) | schema::Value::Float(_) => {
                self.text[span.clone()].trim().replace('_', "")
            }
            other => {
                return Err(self.error(
                    Some(span),
                    key,
                    format!("expected a number, found {}", other.type_str()),
                ))
            }
        };
        if f64::parse_decimal(&text).is_err() {
            return Err(self.error(
                Some(span),
                key,
                format!("`{text}` is not a finite decimal number"),
            ));
        }
        Ok(Decimal {
            text,
            place: format!("line {}, key `{key}`", line_of(self.text, raw.span().start)),
        })
    }

    fn required(&self, raw: &Option<Raw>, key: &str, table: &str) -> Result<Decimal, CaseError> {
        match raw {
            Some(r) => self.decimal(r, key),
            None => Err(self.error(None, key, format!("{table} needs `{key}`"))),
        }
    }

    /// Region `k` of `[[initial.regions]]`: its shape's keys and no others, a level or a
    /// depth, the velocity (0 unless given).
    /// `[particles.graded]` as the text of [`crate::grading`] (`--graded`).
    fn graded(&self, doc: &schema::GradedDoc) -> Result<String, CaseError> {
        let mut head = vec![format!(
            "coarsest={}",
            self.decimal(&doc.coarsest, "particles.graded.coarsest")?
                .text
        )];
        if let Some(ratio) = &doc.ratio {
            head.push(format!(
                "ratio={}",
                self.decimal(ratio, "particles.graded.ratio")?.text
            ));
        }
        for (name, value) in [("seed", &doc.seed), ("iterations", &doc.iterations)] {
            if let Some(v) = value {
                if *v.get_ref() < 0 {
                    return Err(self.error(
                        Some(v.span()),
                        &format!("particles.graded.{name}"),
                        format!("{name} = {}: must not be negative", v.get_ref()),
                    ));
                }
                head.push(format!("{name}={}", v.get_ref()));
            }
        }
        let mut parts = vec![head.join(",")];
        for (k, region) in doc.regions.iter().enumerate() {
            let key = |name: &str| format!("particles.graded.regions[{k}].{name}");
            let shape = region.shape.get_ref().as_str();
            let missing = |name: &str| {
                self.error(
                    Some(region.shape.span()),
                    &key(name),
                    format!("a {shape} region needs `{name}`"),
                )
            };
            let one = |raw: &Option<Raw>, name: &str| -> Result<String, CaseError> {
                let raw = raw.as_ref().ok_or_else(|| missing(name))?;
                Ok(self.decimal(raw, &key(name))?.text)
            };
            let pair = |raw: &Option<[Raw; 2]>, name: &str| -> Result<String, CaseError> {
                let raw = raw.as_ref().ok_or_else(|| missing(name))?;
                Ok(format!(
                    "{},{}",
                    self.decimal(&raw[0], &key(name))?.text,
                    self.decimal(&raw[1], &key(name))?.text
                ))
            };
            let numbers = match shape {
                "disc" => format!(
                    "{},{}",
                    pair(&region.centre, "centre")?,
                    one(&region.radius, "radius")?
                ),
                "rectangle" => format!(
                    "{},{}",
                    pair(&region.lower, "lower")?,
                    pair(&region.upper, "upper")?
                ),
                "polygon" => {
                    let vertices = region
                        .vertices
                        .as_ref()
                        .ok_or_else(|| missing("vertices"))?;
                    (vertices.iter())
                        .map(|v| pair(&Some(v.clone()), "vertices"))
                        .collect::<Result<Vec<_>, _>>()?
                        .join(",")
                }
                "shore" => {
                    let mut n = vec![one(&region.depth, "depth")?, one(&region.height, "height")?];
                    if region.level.is_some() {
                        n.push(one(&region.level, "level")?);
                    }
                    n.join(",")
                }
                other => {
                    return Err(self.error(
                        Some(region.shape.span()),
                        &key("shape"),
                        format!("shape = \"{other}\": expected disc, rectangle, polygon or shore"),
                    ))
                }
            };
            let spacing = self.decimal(&region.spacing, &key("spacing"))?.text;
            parts.push(format!("{shape}:{numbers}={spacing}"));
        }
        Ok(parts.join(";"))
    }

    fn region(&self, k: usize, doc: &RegionDoc) -> Result<RegionSpec, CaseError> {
        let key = |name: &str| format!("initial.regions[{k}].{name}");
        let pair = |raw: &[Raw; 2], name: &str| -> Result<[String; 2], CaseError> {
            Ok([
                self.decimal(&raw[0], &key(name))?.text,
                self.decimal(&raw[1], &key(name))?.text,
            ])
        };
        let need = |raw: &Option<[Raw; 2]>, name: &str| match raw {
            Some(raw) => pair(raw, name),
            None => Err(self.error(
                Some(doc.shape.span()),
                &key(name),
                format!("a {} region needs `{name}`", doc.shape.get_ref()),
            )),
        };
        let what = format!("a {} region", doc.shape.get_ref());
        let present = |names: &[&str]| -> Vec<(&'static str, bool)> {
            let all: [(&'static str, bool); 5] = [
                ("lower", doc.lower.is_some()),
                ("upper", doc.upper.is_some()),
                ("centre", doc.centre.is_some()),
                ("radius", doc.radius.is_some()),
                ("vertices", doc.vertices.is_some()),
            ];
            all.into_iter()
                .filter(|(n, _)| !names.contains(n))
                .collect()
        };
        let shape = match doc.shape.get_ref().as_str() {
            "rectangle" => {
                self.none_of(&present(&["lower", "upper"]), &what)?;
                ShapeSpec::Rectangle(need(&doc.lower, "lower")?, need(&doc.upper, "upper")?)
            }
            "disc" => {
                self.none_of(&present(&["centre", "radius"]), &what)?;
                let radius = self.required(&doc.radius, &key("radius"), &what)?.text;
                ShapeSpec::Disc(need(&doc.centre, "centre")?, radius)
            }
            "polygon" => {
                self.none_of(&present(&["vertices"]), &what)?;
                let Some(vertices) = &doc.vertices else {
                    return Err(self.error(
                        Some(doc.shape.span()),
                        &key("vertices"),
                        "a polygon region needs `vertices = [[x, y], ...]`".to_owned(),
                    ));
                };
                ShapeSpec::Polygon(
                    (vertices.iter())
                        .map(|v| pair(v, "vertices"))
                        .collect::<Result<_, _>>()?,
                )
            }
            other => {
                return Err(self.error(
                    Some(doc.shape.span()),
                    &key("shape"),
                    format!("shape = \"{other}\": expected rectangle, disc or polygon"),
                ))
            }
        };
        let fill = match (&doc.level, &doc.depth) {
            (Some(level), None) => (true, self.decimal(level, &key("level"))?.text),
            (None, Some(depth)) => (false, self.decimal(depth, &key("depth"))?.text),
            _ => {
                return Err(self.error(
                    Some(doc.shape.span()),
                    &key("level"),
                    "give exactly one of `level` (h = max(0, level − Z)) and `depth`".to_owned(),
                ))
            }
        };
        let velocity = |raw: &Option<Raw>, name: &str| match raw {
            Some(raw) => Ok(self.decimal(raw, &key(name))?.text),
            None => Ok("0".to_owned()),
        };
        Ok(RegionSpec {
            shape,
            fill,
            velocity: [velocity(&doc.u, "u")?, velocity(&doc.v, "v")?],
            place: format!(
                "{}: initial region {k} (line {})",
                self.path.display(),
                line_of(self.text, doc.shape.span().start)
            ),
        })
    }

    /// A planar `[sides]` as `--side` words: `x=open`, `x-lower=level:FILE` ...
    fn side_words(&self, sides: &SidesDoc, base: &Path) -> Result<Vec<String>, CaseError> {
        let mut words = Vec::new();
        for (axis, kind) in [("x", &sides.x), ("y", &sides.y)] {
            if let Some(kind) = kind {
                match kind.get_ref().as_str() {
                    "walls" | "open" | "periodic" => {
                        words.push(format!("{axis}={}", kind.get_ref()))
                    }
                    other => {
                        return Err(self.error(
                            Some(kind.span()),
                            &format!("sides.{axis}"),
                            format!("`{other}`: expected walls, open or periodic"),
                        ))
                    }
                }
            }
        }
        let each = [
            ("x_lower", &sides.x_lower),
            ("x_upper", &sides.x_upper),
            ("y_lower", &sides.y_lower),
            ("y_upper", &sides.y_upper),
        ];
        for (key, doc) in each {
            let Some(b) = doc else { continue };
            let what = format!("sides.{key} {}", b.kind.get_ref());
            let file = |f: &Spanned<String>| base.join(f.get_ref()).display().to_string();
            let condition = match self.condition(b, &what)? {
                Some(Condition::Transmissive) => "transmissive".to_owned(),
                Some(Condition::Inflow(q)) => format!("inflow:{}", q.text),
                Some(Condition::Hydrograph(f)) => format!("inflow:{}", file(f)),
                Some(Condition::Outflow(h)) => format!("outflow:{}", h.text),
                Some(Condition::Level(level)) => format!("level:{}", level.text),
                Some(Condition::LevelSeries(f)) => format!("level:{}", file(f)),
                Some(Condition::Wall | Condition::Periodic) | None => {
                    return Err(self.error(
                        Some(b.kind.span()),
                        &format!("sides.{key}.kind"),
                        format!("`{}`: expected transmissive, inflow, outflow or level (walls and periodicity are an axis's kind: x = \"walls\")", b.kind.get_ref()),
                    ))
                }
            };
            words.push(format!("{}={condition}", key.replace('_', "-")));
        }
        Ok(words)
    }

    /// The condition `b` gives (`what` names it in errors), with only the keys its kind
    /// takes: any other key is an error naming it. `None` for an unknown kind.
    fn condition<'b>(
        &self,
        b: &'b BoundaryDoc,
        what: &str,
    ) -> Result<Option<Condition<'b>>, CaseError> {
        let given = [
            ("discharge", b.discharge.is_some()),
            ("depth", b.depth.is_some()),
            ("level", b.level.is_some()),
            ("file", b.file.is_some()),
        ];
        let only = |keys: &[&str]| {
            let others: Vec<(&str, bool)> = (given.iter())
                .filter(|(key, _)| !keys.contains(key))
                .copied()
                .collect();
            self.none_of(&others, what)
        };
        let kind = b.kind.get_ref().as_str();
        Ok(Some(match (kind, &b.file) {
            ("wall" | "periodic" | "transmissive", _) => {
                only(&[])?;
                match kind {
                    "wall" => Condition::Wall,
                    "periodic" => Condition::Periodic,
                    _ => Condition::Transmissive,
                }
            }
            ("inflow", Some(file)) => {
                only(&["file"])?;
                Condition::Hydrograph(file)
            }
            ("inflow", None) => {
                only(&["discharge"])?;
                Condition::Inflow(self.required(&b.discharge, "discharge", what)?)
            }
            ("outflow", _) => {
                only(&["depth"])?;
                Condition::Outflow(self.required(&b.depth, "depth", what)?)
            }
            ("level", Some(file)) => {
                only(&["file"])?;
                Condition::LevelSeries(file)
            }
            ("level", None) => {
                only(&["level"])?;
                Condition::Level(self.required(&b.level, "level", what)?)
            }
            _ => return Ok(None),
        }))
    }

    fn none_of(&self, present: &[(&str, bool)], what: &str) -> Result<(), CaseError> {
        match present.iter().find(|(_, p)| *p) {
            Some((key, _)) => {
                Err(self.error(None, key, format!("`{key}` is not a parameter of {what}")))
            }
            None => Ok(()),
        }
    }

    fn table(
        &self,
        file: &Spanned<String>,
        key: &str,
        columns: &[&str],
    ) -> Result<Table, CaseError> {
        let relative = Path::new(file.get_ref());
        let path = match self.path.parent() {
            Some(dir) if relative.is_relative() => dir.join(relative),
            _ => relative.to_path_buf(),
        };
        read_table(&path, columns).map_err(|mut e| {
            if e.place.is_empty() {
                e.place = format!(
                    "from {} line {}, key `{key}`",
                    self.path.display(),
                    line_of(self.text, file.span().start)
                );
            }
            e
        })
    }
}

/// Reads a CSV table with exactly the header `columns`; every field must be a finite
/// decimal. Errors name the file, the line and the column.
pub fn read_table(path: &Path, columns: &[&str]) -> Result<Table, CaseError> {
    let fail = |place: String, message: String| CaseError {
        file: path.to_path_buf(),
        place,
        message,
    };
    let bytes =
        std::fs::read(path).map_err(|e| fail(String::new(), format!("cannot read: {e}")))?;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .trim(csv::Trim::All)
        .from_reader(bytes.as_slice());
    let header = reader
        .headers()
        .map_err(|e| fail("line 1".into(), format!("bad header: {e}")))?
        .clone();
    let found: Vec<&str> = header.iter().collect();
    if found != columns {
        return Err(fail(
            "line 1".into(),
            format!(
                "header must be `{}`, found `{}`",
                columns.join(","),
                found.join(",")
            ),
        ));
    }
    let mut rows = Vec::new();
    for (k, record) in reader.records().enumerate() {
        let line = k + 2;
        let record =
            record.map_err(|e| fail(format!("line {line}"), format!("malformed row: {e}")))?;
        if record.len() != columns.len() {
            return Err(fail(
                format!("line {line}"),
                format!("{} fields, expected {}", record.len(), columns.len()),
            ));
        }
        let mut row = Vec::with_capacity(columns.len());
        for (field, column) in record.iter().zip(columns) {
            if f64::parse_decimal(field).is_err() {
                return Err(fail(
                    format!("line {line}, column `{column}`"),
                    format!("`{field}` is not a finite decimal number"),
                ));
            }
            row.push(Decimal {
                text: field.to_owned(),
                place: format!("{} line {line}, column `{column}`", path.display()),
            });
        }
        rows.push(row);
    }
    if rows.len() < 2 {
        return Err(fail(
            String::new(),
            format!("needs at least 2 data rows, found {}", rows.len()),
        ));
    }
    Ok(Table {
        file: path.to_path_buf(),
        rows,
    })
}

/// The text of a case file, or an error naming it.
fn read_text(path: &Path) -> Result<String, CaseError> {
    std::fs::read_to_string(path).map_err(|e| CaseError {
        file: path.to_path_buf(),
        place: String::new(),
        message: format!("cannot read: {e}"),
    })
}

/// Reads and validates a case file.
pub fn read_case_file(path: &Path) -> Result<CaseFile, CaseError> {
    let text = read_text(path)?;
    let r = Reader { path, text: &text };
    let doc = r.parse(schema::parse_line)?;
    if let Some(d) = &doc.dimension {
        if *d.get_ref() != 1 {
            return Err(r.error(
                Some(d.span()),
                "dimension",
                format!("dimension = {}: must be 1 or 2", d.get_ref()),
            ));
        }
    }
    let options = r.options(
        &[
            ("precision", &doc.precision),
            ("scheme", &doc.scheme),
            ("kernel", &doc.kernel),
            ("weights", &doc.weights),
            ("volumes", &doc.particles.volumes),
            ("flux", &doc.flux),
            ("integrator", &doc.integrator),
        ],
        &[
            ("smoothing-ratio", &doc.smoothing_ratio),
            ("cfl", &doc.cfl),
            ("t-end", &doc.t_end),
            ("jitter", &doc.particles.jitter),
        ],
        &doc.particles.seed,
    )?;
    let gravity = match &doc.gravity {
        Some(g) => r.decimal(g, "gravity")?,
        None => Decimal {
            text: "9.81".into(),
            place: "default gravity".into(),
        },
    };
    let domain = (
        r.decimal(&doc.domain.a, "a")?,
        r.decimal(&doc.domain.b, "b")?,
    );

    let particles = match (
        &doc.particles.count,
        &doc.particles.file,
        &doc.particles.graded,
    ) {
        (None, None, Some(g)) => ParticleSource::Graded {
            coarsest: r.decimal(&g.coarsest, "particles.graded.coarsest")?,
            ratio: match &g.ratio {
                Some(v) => Some(r.decimal(v, "particles.graded.ratio")?),
                None => None,
            },
            regions: (g.regions.iter().enumerate())
                .map(|(k, region)| {
                    let key = |name: &str| format!("particles.graded.regions[{k}].{name}");
                    Ok([
                        r.decimal(&region.lower, &key("lower"))?,
                        r.decimal(&region.upper, &key("upper"))?,
                        r.decimal(&region.spacing, &key("spacing"))?,
                    ])
                })
                .collect::<Result<_, CaseError>>()?,
        },
        (Some(count), None, None) => {
            let n = *count.get_ref();
            if n < 2 {
                return Err(r.error(
                    Some(count.span()),
                    "count",
                    format!("at least 2 particles are needed, got {n}"),
                ));
            }
            ParticleSource::Uniform(n as usize)
        }
        (None, Some(file), None) => {
            ParticleSource::Table(r.table(file, "file", &["x", "volume"])?)
        }
        _ => {
            return Err(r.error(
                None,
                "particles",
                "give exactly one of `count`, `file` and `[particles.graded]`".into(),
            ))
        }
    };

    let t = &doc.topography;
    let profile = t.profile.get_ref().as_str();
    let topography = match profile {
        "flat" => {
            r.none_of(&[("amplitude", t.amplitude.is_some()), ("height", t.height.is_some()), ("curvature", t.curvature.is_some()), ("centre", t.centre.is_some()), ("position", t.position.is_some()), ("left", t.left.is_some()), ("right", t.right.is_some()), ("file", t.file.is_some()), ("depth", t.depth.is_some()), ("half_width", t.half_width.is_some())], "profile flat")?;
            TopographySource::Profile("flat".into(), vec![("level", r.required(&t.level, "level", "profile flat")?)])
        }
        "sine-exponential" => {
            r.none_of(&[("level", t.level.is_some()), ("height", t.height.is_some()), ("curvature", t.curvature.is_some()), ("centre", t.centre.is_some()), ("position", t.position.is_some()), ("left", t.left.is_some()), ("right", t.right.is_some()), ("file", t.file.is_some()), ("depth", t.depth.is_some()), ("half_width", t.half_width.is_some())], "profile sine-exponential")?;
            let amplitude = match &t.amplitude {
                Some(a) => r.decimal(a, "amplitude")?,
                None => Decimal { text: "0.4".into(), place: "default amplitude".into() },
            };
            TopographySource::Profile("sine-exponential".into(), vec![("amplitude", amplitude)])
        }
        "bump" => {
            r.none_of(&[("level", t.level.is_some()), ("amplitude", t.amplitude.is_some()), ("position", t.position.is_some()), ("left", t.left.is_some()), ("right", t.right.is_some()), ("file", t.file.is_some()), ("depth", t.depth.is_some()), ("half_width", t.half_width.is_some())], "profile bump")?;
            let or = |raw: &Option<Raw>, key: &'static str, default: &str| -> Result<(&'static str, Decimal), CaseError> {
                Ok((key, match raw {
                    Some(v) => r.decimal(v, key)?,
                    None => Decimal { text: default.into(), place: format!("default {key}") },
                }))
            };
            TopographySource::Profile("bump".into(), vec![or(&t.height, "height", "0.2")?, or(&t.curvature, "curvature", "0.05")?, or(&t.centre, "centre", "10")?])
        }
        "step" => {
            r.none_of(&[("level", t.level.is_some()), ("amplitude", t.amplitude.is_some()), ("height", t.height.is_some()), ("curvature", t.curvature.is_some()), ("centre", t.centre.is_some()), ("file", t.file.is_some()), ("depth", t.depth.is_some()), ("half_width", t.half_width.is_some())], "profile step")?;
            TopographySource::Profile("step".into(), vec![("position", r.required(&t.position, "position", "profile step")?), ("left", r.required(&t.left, "left", "profile step")?), ("right", r.required(&t.right, "right", "profile step")?)])
        }
        "table" => {
            r.none_of(&[("level", t.level.is_some()), ("amplitude", t.amplitude.is_some()), ("height", t.height.is_some()), ("curvature", t.curvature.is_some()), ("centre", t.centre.is_some()), ("position", t.position.is_some()), ("left", t.left.is_some()), ("right", t.right.is_some()), ("depth", t.depth.is_some()), ("half_width", t.half_width.is_some())], "profile table")?;
            let file = t.file.as_ref().ok_or_else(|| r.error(None, "file", "profile table needs `file`".into()))?;
            TopographySource::Table(r.table(file, "file", &["x", "z"])?)
        }
        "parabola" => {
            r.none_of(&[("level", t.level.is_some()), ("amplitude", t.amplitude.is_some()), ("height", t.height.is_some()), ("curvature", t.curvature.is_some()), ("position", t.position.is_some()), ("left", t.left.is_some()), ("right", t.right.is_some()), ("file", t.file.is_some())], "profile parabola")?;
            TopographySource::Profile("parabola".into(), vec![("depth", r.required(&t.depth, "depth", "profile parabola")?), ("half_width", r.required(&t.half_width, "half_width", "profile parabola")?), ("centre", r.required(&t.centre, "centre", "profile parabola")?)])
        }
        other => return Err(r.error(Some(t.profile.span()), "profile", format!("unknown profile `{other}` (expected one of: flat, sine-exponential, bump, step, parabola, table)"))),
    };

    let i = &doc.initial;
    let initial = match i.kind.get_ref().as_str() {
        "lake-at-rest" => {
            r.none_of(&[("h", i.h.is_some()), ("u", i.u.is_some()), ("left", i.left.is_some()), ("right", i.right.is_some()), ("position", i.position.is_some()), ("file", i.file.is_some()), ("slope", i.slope.is_some())], "initial kind lake-at-rest")?;
            InitialSource::LakeAtRest(r.required(&i.level, "level", "initial kind lake-at-rest")?)
        }
        "constant" => {
            r.none_of(&[("level", i.level.is_some()), ("left", i.left.is_some()), ("right", i.right.is_some()), ("position", i.position.is_some()), ("file", i.file.is_some()), ("slope", i.slope.is_some())], "initial kind constant")?;
            InitialSource::Constant(r.required(&i.h, "h", "initial kind constant")?, r.required(&i.u, "u", "initial kind constant")?)
        }
        "dam-break" => {
            r.none_of(&[("level", i.level.is_some()), ("h", i.h.is_some()), ("u", i.u.is_some()), ("file", i.file.is_some()), ("slope", i.slope.is_some())], "initial kind dam-break")?;
            InitialSource::DamBreak(r.required(&i.left, "left", "initial kind dam-break")?, r.required(&i.right, "right", "initial kind dam-break")?, r.required(&i.position, "position", "initial kind dam-break")?)
        }
        "table" => {
            r.none_of(&[("level", i.level.is_some()), ("h", i.h.is_some()), ("u", i.u.is_some()), ("left", i.left.is_some()), ("right", i.right.is_some()), ("position", i.position.is_some()), ("slope", i.slope.is_some())], "initial kind table")?;
            let file = i.file.as_ref().ok_or_else(|| r.error(None, "file", "initial kind table needs `file`".into()))?;
            InitialSource::Table(r.table(file, "file", &["x", "h", "u"])?)
        }
        "planar" => {
            r.none_of(&[("h", i.h.is_some()), ("u", i.u.is_some()), ("left", i.left.is_some()), ("right", i.right.is_some()), ("file", i.file.is_some())], "initial kind planar")?;
            InitialSource::Planar(r.required(&i.level, "level", "initial kind planar")?, r.required(&i.slope, "slope", "initial kind planar")?, r.required(&i.position, "position", "initial kind planar")?)
        }
        other => return Err(r.error(Some(i.kind.span()), "kind", format!("unknown initial kind `{other}` (expected one of: lake-at-rest, planar, constant, dam-break, table)"))),
    };

    let boundary = |b: &BoundaryDoc, side: &str| -> Result<BoundarySource, CaseError> {
        let what = format!("{side} boundary {}", b.kind.get_ref());
        let series = |file: &Spanned<String>, column: &str| r.table(file, "file", &["t", column]);
        Ok(match r.condition(b, &what)? {
            Some(Condition::Wall) => BoundarySource::Wall,
            Some(Condition::Periodic) => BoundarySource::Periodic,
            Some(Condition::Transmissive) => BoundarySource::Transmissive,
            Some(Condition::Inflow(q)) => BoundarySource::Inflow(q),
            Some(Condition::Hydrograph(file)) => {
                BoundarySource::Hydrograph(series(file, "discharge")?)
            }
            Some(Condition::Outflow(h)) => BoundarySource::Outflow(h),
            Some(Condition::Level(level)) => BoundarySource::Level(SeriesSource::Constant(level)),
            Some(Condition::LevelSeries(file)) => {
                BoundarySource::Level(SeriesSource::Table(series(file, "level")?))
            }
            None => return Err(r.error(Some(b.kind.span()), "kind", format!("unknown {side} boundary `{}` (expected one of: wall, periodic, transmissive, inflow, outflow, level)", b.kind.get_ref()))),
        })
    };
    let boundaries = (
        boundary(&doc.boundary.left, "left")?,
        boundary(&doc.boundary.right, "right")?,
    );
    if matches!(boundaries.0, BoundarySource::Periodic)
        != matches!(boundaries.1, BoundarySource::Periodic)
    {
        return Err(r.error(
            None,
            "boundary",
            "periodic on one side needs periodic on the other".into(),
        ));
    }

    let snapshot_every = match &doc.output.snapshot_every {
        Some(v) => {
            let d = r.decimal(v, "snapshot_every")?;
            if !f64::parse_decimal(&d.text).is_ok_and(|x| x > 0.0) {
                return Err(r.error(
                    Some(v.span()),
                    "snapshot_every",
                    format!("`{}` must be positive", d.text),
                ));
            }
            Some(d)
        }
        None => None,
    };
    let series_every = match &doc.output.series_every {
        Some(v) if *v.get_ref() >= 1 => Some(*v.get_ref() as u64),
        Some(v) => {
            return Err(r.error(
                Some(v.span()),
                "series_every",
                format!("`{}` must be at least 1", v.get_ref()),
            ))
        }
        None => None,
    };
    let mut plots = Vec::new();
    for p in doc.output.plots.iter().flatten() {
        match p.get_ref().as_str() {
            "profile" | "series" => plots.push(p.get_ref().clone()),
            other => {
                return Err(r.error(
                    Some(p.span()),
                    "plots",
                    format!("unknown plot `{other}` (expected: profile, series)"),
                ))
            }
        }
    }
    let name = doc.name.clone().unwrap_or_else(|| {
        path.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "case".into())
    });
    Ok(CaseFile {
        path: path.to_path_buf(),
        name,
        options,
        gravity,
        domain,
        particles,
        topography,
        initial,
        boundaries,
        snapshot_every,
        series_every,
        plots,
    })
}

/// A decimal parsed at the run's precision (errors name its place).
pub fn at<T: Real>(d: &Decimal) -> Result<T, String> {
    T::parse_decimal(&d.text).map_err(|e| format!("{}: {e}", d.place))
}

/// Piecewise-linear interpolation of column `column` of `table` (sorted by its first column)
/// at `x`; errors if `x` lies outside the table.
pub fn interpolate<T: Real>(table: &[(T, Vec<T>)], x: &T, column: usize) -> Option<T> {
    let k = table.partition_point(|(xk, _)| xk <= x);
    if k == 0 {
        return None;
    }
    let (x0, v0) = &table[k - 1];
    if x0 == x {
        return Some(v0[column].clone());
    }
    let (x1, v1) = table.get(k)?;
    let w = (x.clone() - x0) / (x1.clone() - x0);
    Some(v0[column].clone() + w * (v1[column].clone() - &v0[column]))
}

/// Parses a table at precision `T` into (x, other columns), checking that x increases.
pub fn numeric_table<T: Real>(table: &Table) -> Result<Vec<(T, Vec<T>)>, String> {
    let mut rows: Vec<(T, Vec<T>)> = Vec::with_capacity(table.rows.len());
    for row in &table.rows {
        let x: T = at(&row[0])?;
        if let Some((last, _)) = rows.last() {
            if !(x > *last) {
                return Err(format!(
                    "{}: x = {} does not increase (previous row: {last})",
                    row[0].place, row[0].text
                ));
            }
        }
        let values = row[1..].iter().map(at).collect::<Result<Vec<T>, _>>()?;
        rows.push((x, values));
    }
    Ok(rows)
}

impl TopographySource {
    /// The bottom as a built-in profile, or `None` for a table.
    pub fn profile<T: Real>(&self) -> Result<Option<Topography<T>>, String> {
        let TopographySource::Profile(name, params) = self else {
            return Ok(None);
        };
        let p = |k: usize| at::<T>(&params[k].1);
        Ok(Some(match name.as_str() {
            "flat" => Topography::Flat(p(0)?),
            "sine-exponential" => Topography::SineExponential { amplitude: p(0)? },
            "bump" => Topography::Bump {
                height: p(0)?,
                curvature: p(1)?,
                centre: p(2)?,
            },
            "parabola" => Topography::Parabola {
                depth: p(0)?,
                half_width: p(1)?,
                centre: p(2)?,
            },
            _ => Topography::Step {
                position: p(0)?,
                left: p(1)?,
                right: p(2)?,
            },
        }))
    }
}

impl BoundarySource {
    /// The boundary at precision `T`.
    pub fn at<T: Real>(&self) -> Result<Boundary<T>, String> {
        Ok(match self {
            BoundarySource::Wall => Boundary::Wall,
            BoundarySource::Periodic => Boundary::Periodic,
            BoundarySource::Transmissive => Boundary::Transmissive,
            BoundarySource::Inflow(q) => Boundary::Inflow { discharge: at(q)? },
            BoundarySource::Outflow(h) => Boundary::Outflow { depth: at(h)? },
            BoundarySource::Hydrograph(table) => Boundary::Hydrograph {
                discharge: SeriesSource::Table(table.clone()).at()?,
            },
            BoundarySource::Level(series) => Boundary::Level {
                level: series.at()?,
            },
        })
    }
}

/// A planar case file: `dimension = 2`, the built-in planar case it runs (its rectangle,
/// bottom, initial state and side conditions) and the options of the run, every number as
/// written. The command line's options win over the file's.
///
/// ```toml
/// dimension = 2
/// case = "lake-at-rest-2d"    # lake-at-rest-2d, perturbed-lake-2d, channel-g3-2d,
///                             # radial-dam-break, lake-islands-2d, thacker-2d, ...; without
///                             # it terrain-2d: walls, a bottom from [topography], H = 0
/// [domain]                    # optional: the rectangle instead of the case's (walls);
/// lower = [0, 0]              # terrain-2d's is by default its grid's extent
/// upper = [10, 10]
/// precision = "mp113"         # optional; also: scheme (sph-hu, sph, sph-hr, sph-hr2), weights, kernel,
/// t_end = 10                  # smoothing_ratio, flux, integrator, cfl
/// [particles]                 # optional
/// counts = [48, 48]           # a lattice of nx × ny (or file = "cloud.csv": x,y,volume)
/// lattice = "hex"             # square or hex
/// jitter = 0.3                # with seed
/// seed = 7
/// volumes = "voronoi"         # uniform or voronoi
/// [topography]                # optional: the bottom from a grid instead of the case's
/// file = "valley.asc"         # an Esri ASCII grid, relative to this file
/// scale = -1                  # Z = scale · v + offset (depths positive down: −1)
/// offset = 0
/// [initial]                   # optional: at rest under a level instead of the case's state
/// level = 1.2                 # h = max(0, level − Z): dry above it (sph-hr); or
///                             # level_file = "levels.asc" / depth_file = "depths.asc": a
///                             # grid (.asc or .tif) of levels or of depths, at rest; or
///                             # particles = "state.csv": x,y,h,u,v per particle, in the
///                             # cloud's order (a solution.csv's columns of the same cloud)
/// [[initial.regions]]         # optional, any number, later ones winning
/// shape = "rectangle"         # lower, upper; or "disc": centre, radius; or "polygon":
/// lower = [0, 7]              # vertices = [[x, y], ...] (even–odd rule)
/// upper = [10, 10]
/// level = 1.5                 # or depth = d
/// u = 0                       # optional velocity (u, v), 0 by default
/// [sides]                     # optional: axis kinds (walls, open, periodic) and the
/// x = "open"                  # conditions of open sides (transmissive by default):
/// x_lower = { kind = "level", file = "wave.csv" }   # level (level = H or file: t,level),
/// x_upper = { kind = "transmissive" }               # inflow (discharge = q or file:
///                             # t,discharge), outflow (depth); x_lower … y_upper
/// [[gauges]]                  # optional, any number: gauges.csv
/// name = "valley"
/// x = 5
/// y = 5
/// [output]                    # optional
/// snapshot_every = 1          # VTU snapshots and a PVD series
/// checkpoint_every = 5
/// gauge_every = 5             # steps between gauge readings (1 by default)
/// maxima = true               # max_depth, max_speed, arrival_time columns and maps
/// arrival_depth = 0.01        # with maxima: reached when h ≥ this (0.001 by default)
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarFile {
    /// The file.
    pub path: PathBuf,
    /// The built-in planar case.
    pub case: String,
    /// (option name as on the command line, value as written).
    pub options: Vec<(&'static str, String)>,
    /// The cloud file, relative to the case file's directory.
    pub cloud: Option<PathBuf>,
    /// The terrain grid file, relative to the case file's directory.
    pub topography: Option<PathBuf>,
    /// `[[initial.regions]]`, in order.
    pub regions: Vec<RegionSpec>,
    /// `[[gauges]]`, as `NAME,X,Y`.
    pub gauges: Vec<String>,
    /// `[initial] level_file` (true) or `depth_file` (false), relative to the case file's
    /// directory.
    pub initial_grid: Option<(bool, PathBuf)>,
    /// `[initial] particles`: a file `x,y,h,u,v`, relative to the case file's directory.
    pub initial_particles: Option<PathBuf>,
    /// `[domain] lower, upper`.
    pub domain: Option<[[String; 2]; 2]>,
    /// `[sides]`, as `--side` words (series files relative to the case file's directory).
    pub sides: Vec<String>,
}

/// Reads `path` as a planar case file if it says `dimension = 2`; `None` for a 1D file
/// (no `dimension`, or 1), which [`read_case_file`] reads.
pub fn read_planar_file(path: &Path) -> Result<Option<PlanarFile>, CaseError> {
    let text = read_text(path)?;
    let r = Reader { path, text: &text };
    let value = r.parse(schema::parse_table)?;
    match value.get("dimension") {
        None => return Ok(None),
        Some(d) if d.as_integer() == Some(1) => return Ok(None),
        Some(d) if d.as_integer() == Some(2) => {}
        Some(d) => {
            return Err(r.error(
                None,
                "dimension",
                format!("dimension = {d}: must be 1 or 2"),
            ))
        }
    }
    let doc = r.parse(schema::parse_planar)?;
    let mut options = r.options(
        &[
            ("precision", &doc.precision),
            ("scheme", &doc.scheme),
            ("kernel", &doc.kernel),
            ("weights", &doc.weights),
            ("flux", &doc.flux),
            ("integrator", &doc.integrator),
            ("lattice", &doc.particles.lattice),
            ("volumes", &doc.particles.volumes),
        ],
        &[
            ("smoothing-ratio", &doc.smoothing_ratio),
            ("cfl", &doc.cfl),
            ("t-end", &doc.t_end),
            ("jitter", &doc.particles.jitter),
            ("snapshot-every", &doc.output.snapshot_every),
            ("checkpoint-every", &doc.output.checkpoint_every),
        ],
        &doc.particles.seed,
    )?;
    if let Some(graded) = &doc.particles.graded {
        options.push(("graded", r.graded(graded)?));
    }
    if let Some(counts) = &doc.particles.counts {
        let [nx, ny] = *counts.get_ref();
        if nx < 2 || ny < 2 {
            return Err(r.error(
                Some(counts.span()),
                "counts",
                format!("counts = [{nx}, {ny}]: at least 2 particles along each axis"),
            ));
        }
        options.push(("particles", format!("{nx}x{ny}")));
    }
    let base = path.parent().unwrap_or(Path::new("."));
    let cloud = doc.particles.file.as_ref().map(|f| base.join(f.get_ref()));
    let topography = doc.topography.as_ref().map(|t| base.join(t.file.get_ref()));
    if let Some(t) = &doc.topography {
        for (key, value) in [("scale", &t.scale), ("offset", &t.offset)] {
            if let Some(v) = value {
                let text = r.decimal(v, &format!("topography.{key}"))?.text;
                options.push((
                    if key == "scale" {
                        "topography-scale"
                    } else {
                        "topography-offset"
                    },
                    text,
                ));
            }
        }
    }
    let mut regions = Vec::new();
    let mut initial_grid = None;
    let mut initial_particles = None;
    if let Some(initial) = &doc.initial {
        let given = [
            ("level", initial.level.is_some()),
            ("level_file", initial.level_file.is_some()),
            ("depth_file", initial.depth_file.is_some()),
            ("particles", initial.particles.is_some()),
        ];
        if given.iter().filter(|(_, g)| *g).count() > 1 {
            return Err(r.error(
                None,
                "initial",
                "give at most one of `level`, `level_file`, `depth_file` and `particles`"
                    .to_owned(),
            ));
        }
        initial_particles = (initial.particles.as_ref()).map(|f| base.join(f.get_ref()));
        if let Some(level) = &initial.level {
            options.push(("level", r.decimal(level, "initial.level")?.text));
        }
        for (is_level, file) in [(true, &initial.level_file), (false, &initial.depth_file)] {
            if let Some(f) = file {
                initial_grid = Some((is_level, base.join(f.get_ref())));
            }
        }
        for (k, region) in initial.regions.iter().enumerate() {
            regions.push(r.region(k, region)?);
        }
    }
    let out = &doc.output;
    if let Some(every) = &out.gauge_every {
        if *every.get_ref() < 1 {
            return Err(r.error(
                Some(every.span()),
                "output.gauge_every",
                format!("gauge_every = {}: must be at least 1", every.get_ref()),
            ));
        }
        options.push(("gauge-every", every.get_ref().to_string()));
    }
    match (out.maxima, &out.arrival_depth) {
        (Some(true), depth) => {
            options.push(("maxima", "true".to_owned()));
            if let Some(d) = depth {
                options.push(("arrival-depth", r.decimal(d, "output.arrival_depth")?.text));
            }
        }
        (_, Some(d)) => {
            return Err(r.error(
                Some(d.span()),
                "output.arrival_depth",
                "applies with `maxima = true`".to_owned(),
            ))
        }
        _ => {}
    }
    let mut gauges = Vec::new();
    for g in &doc.gauges {
        let name = g.name.get_ref();
        if name.is_empty() || name.contains(',') {
            return Err(r.error(
                Some(g.name.span()),
                "gauges.name",
                format!("name = \"{name}\": must be non-empty and hold no comma"),
            ));
        }
        let (x, y) = (r.decimal(&g.x, "gauges.x")?, r.decimal(&g.y, "gauges.y")?);
        gauges.push(format!("{name},{},{}", x.text, y.text));
    }
    let domain = match &doc.domain {
        None => None,
        Some(d) => {
            let pair = |raw: &[Raw; 2], key: &str| -> Result<[String; 2], CaseError> {
                Ok([r.decimal(&raw[0], key)?.text, r.decimal(&raw[1], key)?.text])
            };
            Some([
                pair(&d.lower, "domain.lower")?,
                pair(&d.upper, "domain.upper")?,
            ])
        }
    };
    let sides = match &doc.sides {
        None => Vec::new(),
        Some(sides) => r.side_words(sides, base)?,
    };
    Ok(Some(PlanarFile {
        path: path.to_path_buf(),
        sides,
        case: (doc.case.as_ref()).map_or_else(|| "terrain-2d".to_owned(), |c| c.get_ref().clone()),
        domain,
        options,
        cloud,
        topography,
        regions,
        gauges,
        initial_grid,
        initial_particles,
    }))
}
