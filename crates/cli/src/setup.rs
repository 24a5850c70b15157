//! Turns a case (built-in or a case file) into a model specification, bottom, initial state
//! and, for the built-in cases, the exact solution, at the run's precision.

use crate::case_file::{
    at, interpolate, numeric_table, CaseFile, InitialSource, ParticleSource, TopographySource,
};
use crate::error::CliError;
use crate::options::RunOptions;
use std::path::Path;
use std::sync::Arc;
use wbsph::real::Real;
use wbsph::sph::plane::{PlanarParticles, Rectangle};
use wbsph::sph::{Particles, VolumeKind};
use wbsph::swe::{ExactCase, ModelSpec, PaperCase, PlanarCase, PlanarSpec};

/// A built-in case or a case file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CaseSource {
    /// One of the paper's cases (and the line's dry-land ones).
    Paper(PaperCase),
    /// A line case file, read and validated.
    File(Arc<CaseFile>),
    /// A built-in planar case (planar case files name one, with their options).
    Planar(PlanarCase),
}

impl CaseSource {
    /// The case's name.
    pub fn name(&self) -> String {
        match self {
            CaseSource::Paper(case) => case.to_string(),
            CaseSource::File(file) => file.name.clone(),
            CaseSource::Planar(case) => case.name().to_owned(),
        }
    }
}

/// A case made concrete at precision `T`.
pub struct Prepared<T> {
    /// Domain, particles, boundaries, gravity (ℓ/Δx set by the caller).
    pub spec: ModelSpec<T>,
    /// Bottom at the particles.
    pub bottom: Vec<T>,
    /// Initial depth and discharge at the particles.
    pub h: Vec<T>,
    /// Initial discharge.
    pub q: Vec<T>,
    /// Exact solution, if the case has one.
    pub exact: Option<ExactCase<T>>,
    /// The case's own end time.
    pub t_end: Option<T>,
}

fn case_error(file: &CaseFile, message: String) -> CliError {
    CliError::Case(format!("{}: {message}", file.path.display()))
}

/// Prepares `source` with `particles` uniform particles (built-in cases, or a case file
/// with `count`), `initial_exact` selecting the exact steady state as initial state.
/// `disorder` = (F, seed, volumes) jitters the uniform particles; `grading` lays a built-in
/// case's particles by a rule instead (a graded line).
pub fn prepare<T: Real>(
    source: &CaseSource,
    particles: Option<usize>,
    initial_exact: bool,
    disorder: Option<(T, u64, VolumeKind)>,
    grading: Option<&wbsph::sph::LineGrading>,
) -> Result<Prepared<T>, CliError> {
    let jitter = |spec: ModelSpec<T>| match &disorder {
        Some((amplitude, seed, volumes)) => spec.with_jitter(amplitude.clone(), *seed, *volumes),
        None => spec,
    };
    match source {
        CaseSource::Paper(case) => {
            let spec = jitter(case.spec::<T>(particles.unwrap_or(200)));
            let spec = match grading {
                Some(rule) => spec.with_line_grading(rule)?,
                None => spec,
            };
            let bottom = spec.bottom_at_particles(&case.topography())?;
            let x = spec.particles()?;
            let exact = case.exact::<T>(spec.gravity());
            let (h, q) = if initial_exact && matches!(exact, ExactCase::Steady(_)) {
                x.positions()
                    .iter()
                    .zip(&bottom)
                    .map(|(x, z)| exact.at(x, z, &T::zero()))
                    .unzip()
            } else {
                case.initial_state(x.positions(), &bottom)
            };
            Ok(Prepared {
                spec,
                bottom,
                h,
                q,
                exact: Some(exact),
                t_end: Some(case.end_time()),
            })
        }
        CaseSource::File(file) => prepare_file(file, particles, jitter),
        CaseSource::Planar(case) => Err(CliError::Case(format!(
            "{}: a planar case has no line set-up",
            case.name()
        ))),
    }
}

/// Parses a decimal option at the run's precision.
pub(crate) fn parse_at<T: Real>(option: &'static str, text: &str) -> Result<T, CliError> {
    T::parse_decimal(text).map_err(|e| CliError::option(option, text, &e.to_string()))
}

/// The lattice of a planar run unless given: the case's; for `terrain-2d` 64 along x and
/// as many along y as keep the spacings about equal.
pub(crate) fn default_counts<T: Real>(case: PlanarCase, domain: &Rectangle<T>) -> (usize, usize) {
    match case {
        PlanarCase::Terrain => {
            let ratio = domain.length(1).as_f64() / domain.length(0).as_f64();
            (64, ((64.0 * ratio).round() as usize).max(2))
        }
        _ => case.default_counts(),
    }
}

/// The planar spec of `options` at precision `T`: the run's rectangle (checked to be covered
/// by `terrain`, the grid of `--topography` read once by the caller), the case's lattice
/// (its counts unless given), jitter and seed, or the cloud file's particles (checked
/// against the rectangle); the volumes, weights and ℓ/Δx.
pub(crate) fn planar_spec<T: Real>(
    options: &RunOptions,
    case: PlanarCase,
    terrain: Option<&wbsph::swe::TerrainGrid<T>>,
) -> Result<PlanarSpec<T>, CliError> {
    let layout = &options.layout;
    let sides = crate::sides::parse_sides::<T>(&layout.sides)?;
    let mut domain = planar_domain::<T>(options, case, terrain)?;
    for (boundary, kind) in domain.boundaries.iter_mut().zip(sides.kinds) {
        if let Some(kind) = kind {
            *boundary = kind;
        }
    }
    if let (Some(grid), Some(file)) = (terrain, &layout.terrain) {
        check_covers(grid, &domain, "topography file", &file.path)?;
    }
    let given = match &layout.cloud {
        None => None,
        Some(path) => {
            let (positions, volumes, lengths) = read_cloud::<T>(path)?;
            let fail = |e: wbsph::sph::plane::GeometryError| {
                CliError::Case(format!("{}: {e}", path.display()))
            };
            let particles = PlanarParticles::new(positions, volumes, &domain).map_err(fail)?;
            Some(match lengths {
                Some(lengths) => particles.with_smoothing_lengths(lengths).map_err(fail)?,
                None => particles,
            })
        }
    };
    let counts = layout
        .counts
        .unwrap_or_else(|| default_counts(case, &domain));
    let ratio = parse_at("smoothing-ratio", &options.smoothing_ratio)?;
    let grading = match &layout.graded {
        None => None,
        Some(text) => {
            // The shore's still level: the run's --level, else the case's own.
            let level = match &layout.level {
                Some(level) => parse_at::<f64>("level", level)?,
                None => case.initial_level::<f64>(),
            };
            Some(crate::grading::parse_grading(text, level)?)
        }
    };
    Ok(PlanarSpec {
        grading,
        lattice: layout.lattice,
        jitter: parse_at("jitter", &layout.jitter)?,
        seed: layout.seed,
        given,
        volumes: layout.volumes,
        domain: Some(domain),
        sides: sides.side_conditions(),
        ..PlanarSpec::lattice(counts, ratio, options.weights)
    })
}

/// The terrain of `file` at precision `T`: errors name the file and the line, key, row and
/// column.
pub(crate) fn read_terrain<T: Real>(
    file: &crate::options::TerrainFile,
) -> Result<wbsph::swe::TerrainGrid<T>, CliError> {
    read_grid(file, "topography file")
}

/// The rectangle of a planar run at precision `T`: `--domain` / `[domain]` if given (walls
/// on every side), else for `terrain-2d` the extent of its terrain grid, else the case's.
fn planar_domain<T: Real>(
    options: &RunOptions,
    case: PlanarCase,
    terrain: Option<&wbsph::swe::TerrainGrid<T>>,
) -> Result<Rectangle<T>, CliError> {
    let layout = &options.layout;
    let walls = [wbsph::sph::plane::AxisBoundary::Walls; 2];
    let corners = match (&layout.domain, case, terrain) {
        (Some([lower, upper]), _, _) => {
            let at = |p: &[String; 2]| -> Result<[T; 2], CliError> {
                Ok([parse_at("domain", &p[0])?, parse_at("domain", &p[1])?])
            };
            (at(lower)?, at(upper)?)
        }
        (None, PlanarCase::Terrain, Some(grid)) => grid.extent(),
        (None, PlanarCase::Terrain, None) => {
            return Err(CliError::option(
                "topography",
                "",
                "terrain-2d needs a bottom or a rectangle: give --topography FILE (the rectangle is then the grid's extent) or --domain X0,Y0,X1,Y1",
            ))
        }
        (None, _, _) => return Ok(case.domain::<T>()),
    };
    let text = format!(
        "[{}, {}] × [{}, {}]",
        corners.0[0], corners.1[0], corners.0[1], corners.1[1]
    );
    Rectangle::new(corners.0, corners.1, walls)
        .map_err(|e| CliError::option("domain", &text, &e.to_string()))
}

/// Reads a grid file (`.tif`/`.tiff` as GeoTIFF, anything else as an Esri ASCII grid) at
/// precision `T`, each value v as scale · v + offset; errors begin with `label` and the
/// file.
pub(crate) fn read_grid<T: Real>(
    file: &crate::options::TerrainFile,
    label: &str,
) -> Result<wbsph::swe::TerrainGrid<T>, CliError> {
    let path = &file.path;
    let fail = |what: String| CliError::Case(format!("{label} {}: {what}", path.display()));
    let scale: T = parse_at("topography-scale", &file.scale)?;
    let offset: T = parse_at("topography-offset", &file.offset)?;
    let bytes = std::fs::read(path).map_err(|e| fail(format!("cannot read it: {e}")))?;
    let extension = (path.extension().and_then(|e| e.to_str()))
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    match extension.as_str() {
        "tif" | "tiff" => wbsph::swe::TerrainGrid::from_geotiff(&bytes, &scale, &offset),
        // Anything else is read as an Esri ASCII grid, whatever its extension.
        _ => {
            let text = String::from_utf8(bytes).map_err(|e| {
                fail(format!(
                    "not a GeoTIFF (.tif), so read as an Esri ASCII grid, which is text: {e}"
                ))
            })?;
            wbsph::swe::TerrainGrid::from_esri_ascii(&text, &scale, &offset)
        }
    }
    .map_err(|e| fail(e.to_string()))
}

/// Checks that `grid`, read from `path`, covers `domain`; the error begins with `label` and
/// the file.
pub(crate) fn check_covers<T: Real>(
    grid: &wbsph::swe::TerrainGrid<T>,
    domain: &Rectangle<T>,
    label: &str,
    path: &Path,
) -> Result<(), CliError> {
    let (low, high) = grid.extent();
    if (0..2).any(|a| low[a] > domain.lower[a] || high[a] < domain.upper[a]) {
        return Err(CliError::Case(format!(
            "{label} {}: the grid's extent [{}, {}] × [{}, {}] does not cover the run's rectangle [{}, {}] × [{}, {}]",
            path.display(),
            low[0], high[0], low[1], high[1],
            domain.lower[0], domain.upper[0], domain.lower[1], domain.upper[1]
        )));
    }
    Ok(())
}

/// A cloud file's particles: positions, volumes and, for a graded cloud, the smoothing
/// lengths.
pub type CloudRows<T> = (Vec<nalgebra::Vector2<T>>, Vec<T>, Option<Vec<T>>);

/// Reads a cloud file: a CSV with the header `x,y,volume`, or `x,y,volume,smoothing_length`
/// for a graded cloud (as a graded run writes `DIR/cloud.csv`), and one row per particle,
/// the values parsed at the run's precision. Errors name the file, the line and the value.
pub fn read_cloud<T: Real>(path: &Path) -> Result<CloudRows<T>, CliError> {
    use std::io::BufRead;
    let graded = ["x", "y", "volume", "smoothing_length"];
    // The header alone decides the columns (an unreadable file fails below, by name).
    let mut first = String::new();
    if let Ok(f) = std::fs::File::open(path) {
        let _ = std::io::BufReader::new(f).read_line(&mut first);
    }
    let header: Vec<&str> = first.split(',').map(str::trim).collect();
    let columns: &[&str] = if header == graded {
        &graded
    } else {
        &graded[..3]
    };
    let rows = read_particle_rows::<T>(path, columns, "the cloud file")?;
    let mut positions = Vec::with_capacity(rows.len());
    let mut volumes = Vec::with_capacity(rows.len());
    let mut lengths = Vec::new();
    for row in rows {
        let mut r = row.into_iter();
        let mut next = || r.next().expect("the header's columns");
        let (x, y, volume) = (next(), next(), next());
        positions.push(nalgebra::Vector2::new(x, y));
        volumes.push(volume);
        if columns.len() == 4 {
            lengths.push(next());
        }
    }
    Ok((positions, volumes, (columns.len() == 4).then_some(lengths)))
}

/// Reads a CSV file with exactly the header `columns` and at least one row, every value
/// parsed at precision `T`; errors name the file (`what` when it cannot be read), the line,
/// the column and the text.
pub(crate) fn read_particle_rows<T: Real>(
    path: &Path,
    columns: &[&str],
    what: &str,
) -> Result<Vec<Vec<T>>, CliError> {
    let fail = |message: String| CliError::Case(format!("{}: {message}", path.display()));
    let text =
        std::fs::read_to_string(path).map_err(|e| fail(format!("cannot read {what}: {e}")))?;
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let header = reader.headers().map_err(|e| fail(e.to_string()))?.clone();
    let found: Vec<&str> = header.iter().collect();
    if found != columns {
        return Err(fail(format!(
            "the header must be {}, not {}",
            columns.join(","),
            found.join(",")
        )));
    }
    let mut rows = Vec::new();
    for (k, record) in reader.records().enumerate() {
        let line = k + 2;
        let record = record.map_err(|e| fail(format!("line {line}: {e}")))?;
        let row = (0..columns.len())
            .map(|i| {
                let text = record.get(i).unwrap_or("");
                T::parse_decimal(text)
                    .map_err(|e| fail(format!("line {line}: {} = `{text}`: {e}", columns[i])))
            })
            .collect::<Result<Vec<T>, CliError>>()?;
        rows.push(row);
    }
    if rows.is_empty() {
        return Err(fail("no particles".to_owned()));
    }
    Ok(rows)
}

fn prepare_file<T: Real>(
    file: &CaseFile,
    particles: Option<usize>,
    jitter: impl Fn(ModelSpec<T>) -> ModelSpec<T>,
) -> Result<Prepared<T>, CliError> {
    let fail = |m: String| case_error(file, m);
    let a: T = at(&file.domain.0).map_err(fail)?;
    let b: T = at(&file.domain.1).map_err(fail)?;
    let spec = match (&file.particles, particles) {
        (ParticleSource::Uniform(n), count) => ModelSpec::uniform(a, b, count.unwrap_or(*n)),
        (ParticleSource::Table(_) | ParticleSource::Graded { .. }, Some(_)) => {
            return Err(CliError::option(
                "particles",
                &particles.unwrap_or(0).to_string(),
                "the case file gives the particles (a table, or a graded rule)",
            ))
        }
        (
            ParticleSource::Graded {
                coarsest,
                ratio,
                regions,
            },
            None,
        ) => {
            // A line is geometry: the rule is read in f64, the cells held in T.
            let number = |d: &crate::case_file::Decimal| at::<f64>(d);
            let rule = wbsph::sph::LineGrading {
                coarsest: number(coarsest).map_err(fail)?,
                ratio: match ratio {
                    Some(r) => number(r).map_err(fail)?,
                    None => 1.25,
                },
                regions: (regions.iter())
                    .map(|[lo, hi, s]| Ok((number(lo)?, number(hi)?, number(s)?)))
                    .collect::<Result<_, String>>()
                    .map_err(fail)?,
            };
            let set = rule
                .particles(&a, &b)
                .map_err(|e| case_error(file, e.to_string()))?;
            ModelSpec::with_particles(a, b, set).with_graded_smoothing()
        }
        (ParticleSource::Table(table), None) => {
            let rows = table
                .rows
                .iter()
                .map(|r| Ok((at::<T>(&r[0])?, at::<T>(&r[1])?)))
                .collect::<Result<Vec<_>, String>>()
                .map_err(fail)?;
            let (x, w): (Vec<T>, Vec<T>) = rows.into_iter().unzip();
            let set = Particles::new(x, w).map_err(|e| {
                CliError::Case(format!(
                    "{}: {e} (rows count from line 2)",
                    table.file.display()
                ))
            })?;
            ModelSpec::with_particles(a, b, set)
        }
    };
    let left = file.boundaries.0.at::<T>().map_err(fail)?;
    let right = file.boundaries.1.at::<T>().map_err(fail)?;
    let spec = jitter(spec)
        .with_boundaries(left, right)
        .with_gravity(at(&file.gravity).map_err(fail)?);
    let set = spec.particles()?;
    let x = set.positions();
    let bottom = match &file.topography {
        TopographySource::Table(table) => {
            let rows = numeric_table::<T>(table).map_err(fail)?;
            x.iter()
                .enumerate()
                .map(|(i, xi)| {
                    interpolate(&rows, xi, 0).ok_or_else(|| {
                        CliError::Case(format!(
                            "{}: the table covers [{}, {}] but particle {i} is at x = {xi}",
                            table.file.display(),
                            rows[0].0,
                            rows[rows.len() - 1].0
                        ))
                    })
                })
                .collect::<Result<Vec<T>, _>>()?
        }
        profile => {
            let topography = profile.profile::<T>().map_err(fail)?.expect("a profile");
            x.iter().map(|xi| topography.elevation(xi)).collect()
        }
    };
    let (h, q): (Vec<T>, Vec<T>) = match &file.initial {
        InitialSource::LakeAtRest(level) => {
            let level: T = at(level).map_err(fail)?;
            (
                (bottom.iter())
                    .map(|z| (level.clone() - z).max(T::zero()))
                    .collect(),
                vec![T::zero(); x.len()],
            )
        }
        InitialSource::Planar(level, slope, position) => {
            let (level, slope, position): (T, T, T) = (
                at(level).map_err(fail)?,
                at(slope).map_err(fail)?,
                at(position).map_err(fail)?,
            );
            let h = (x.iter().zip(&bottom))
                .map(|(xi, z)| {
                    let surface = level.clone() + slope.clone() * (xi.clone() - &position);
                    (surface - z).max(T::zero())
                })
                .collect();
            (h, vec![T::zero(); x.len()])
        }
        InitialSource::Constant(h, u) => {
            let (h, u): (T, T) = (at(h).map_err(fail)?, at(u).map_err(fail)?);
            (vec![h.clone(); x.len()], vec![h * u; x.len()])
        }
        InitialSource::DamBreak(left, right, position) => {
            let (l, r, p): (T, T, T) = (
                at(left).map_err(fail)?,
                at(right).map_err(fail)?,
                at(position).map_err(fail)?,
            );
            (
                x.iter()
                    .map(|xi| if *xi < p { l.clone() } else { r.clone() })
                    .collect(),
                vec![T::zero(); x.len()],
            )
        }
        InitialSource::Table(table) => {
            let rows = numeric_table::<T>(table).map_err(fail)?;
            let mut h = Vec::with_capacity(x.len());
            let mut q = Vec::with_capacity(x.len());
            for (i, xi) in x.iter().enumerate() {
                let outside = || {
                    CliError::Case(format!(
                        "{}: the table covers [{}, {}] but particle {i} is at x = {xi}",
                        table.file.display(),
                        rows[0].0,
                        rows[rows.len() - 1].0
                    ))
                };
                let hi = interpolate(&rows, xi, 0).ok_or_else(outside)?;
                let ui = interpolate(&rows, xi, 1).ok_or_else(outside)?;
                q.push(hi.clone() * ui);
                h.push(hi);
            }
            (h, q)
        }
    };
    Ok(Prepared {
        spec,
        bottom,
        h,
        q,
        exact: None,
        t_end: None,
    })
}
