//! The TOML schema of `wbsph` case files: the documents as written, before any number is
//! read.
//!
//! Every number stays a [`Raw`] value, its text and its place in the file, so that the tool
//! parses it at the run's precision (a 113-bit run sees `0.1` as 0.1 correctly rounded to 113
//! bits; a TOML float would go through f64), and every error names the line. Unknown keys
//! are errors naming the key (`deny_unknown_fields`). The fields of each document are the
//! keys of its table, of the same names; what they mean is in `wbsph-cli`'s case-file
//! reader, which checks and converts them.
//!
//! The schema is a crate of its own, with no dependency on the numerics, so that the
//! deserializers serde derives for it are compiled once and not again after every change in
//! the library (about 5 s of the 60 s the binary takes to rebuild).
//!
//! ```
//! let doc = wbsph_case_schema::parse_planar(
//!     "dimension = 2\ncase = \"lake-at-rest-2d\"\n[particles]\ncounts = [16, 16]\n",
//! )
//! .unwrap();
//! assert_eq!(doc.case.unwrap().into_inner(), "lake-at-rest-2d");
//! assert_eq!(*doc.particles.counts.unwrap().get_ref(), [16, 16]);
//! ```

#![warn(missing_docs)]

/// A line case file's documents.
pub mod line;
/// A planar case file's documents.
pub mod plane;

pub use line::{
    BoundaryDoc, BoundaryPairDoc, DomainDoc, FileDoc, InitialDoc, LineGradedDoc, LineRefineDoc,
    OutputDoc, ParticlesDoc, TopographyDoc,
};
pub use plane::{
    GaugeDoc, GradedDoc, GridDoc, PlanarDoc, PlanarDomainDoc, PlanarInitialDoc, PlanarOutputDoc,
    PlanarParticlesDoc, RefineDoc, RegionDoc, SidesDoc,
};
pub use toml::de::Error;
pub use toml::{Spanned, Table, Value};

/// A value as written in the file, with its place.
pub type Raw = Spanned<Value>;

// `#[inline(never)]` on the three: inlined into the caller (they are small enough for that
// across crates), the deserializers would be compiled again in the caller's crate.

/// A line case file's text as its document, or TOML's error (message and byte span).
#[inline(never)]
pub fn parse_line(text: &str) -> Result<FileDoc, Error> {
    toml::from_str(text)
}

/// A planar case file's text as its document, or TOML's error.
#[inline(never)]
pub fn parse_planar(text: &str) -> Result<PlanarDoc, Error> {
    toml::from_str(text)
}

/// A case file's text as a plain TOML table (to read `dimension` before the document), or
/// TOML's error.
#[inline(never)]
pub fn parse_table(text: &str) -> Result<Table, Error> {
    toml::from_str(text)
}

// The README's example is compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
