//! The error of a value read from a scene, a sweep or the page: the field it
//! is in, as a path in the file (`robots[2].start`, `params.stiffness`,
//! `map.rows`), and what is wrong with it. Shared by the core's parameter
//! checks and the formats' own, so that a caller can tell which field is
//! wrong without reading the message.

/// A value that is wrong, and where. Shown as `PATH: PROBLEM`, or as the
/// problem alone when it is about no one field (JSON that does not parse, a
/// file that cannot be read).
///
/// ```
/// use avi_playground::error::FieldError;
///
/// let e = FieldError::new("robots[0].goal", "must be two finite numbers [x, y]");
/// assert_eq!(e.path.as_deref(), Some("robots[0].goal"));
/// assert_eq!(e.to_string(), "robots[0].goal: must be two finite numbers [x, y]");
/// assert_eq!(FieldError::whole("not JSON").to_string(), "not JSON");
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FieldError {
    /// The field, as a path in the file; None when the error is about no one field.
    pub path: Option<String>,
    /// What is wrong with it, as read after `PATH: `.
    pub problem: String,
}

impl FieldError {
    /// An error in the field at `path`.
    pub fn new(path: impl Into<String>, problem: impl Into<String>) -> FieldError {
        FieldError { path: Some(path.into()), problem: problem.into() }
    }

    /// An error about no one field.
    pub fn whole(problem: impl Into<String>) -> FieldError {
        FieldError { path: None, problem: problem.into() }
    }

    /// True when the error is in the field at `path` or in a field inside it
    /// (`robots[0]` holds `robots[0].start`).
    ///
    /// ```
    /// use avi_playground::error::FieldError;
    ///
    /// let e = FieldError::new("robots[10].start", "is off the map");
    /// assert!(e.is_in("robots[10]") && e.is_in("robots[10].start"));
    /// assert!(!e.is_in("robots[1]") && !e.is_in("robots[10].goal"));
    /// ```
    pub fn is_in(&self, path: &str) -> bool {
        self.path
            .as_deref()
            .is_some_and(|p| p.strip_prefix(path).is_some_and(|rest| rest.is_empty() || rest.starts_with(['.', '['])))
    }
}

impl std::fmt::Display for FieldError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.path {
            Some(path) => write!(f, "{path}: {}", self.problem),
            None => f.write_str(&self.problem),
        }
    }
}

impl std::error::Error for FieldError {}

impl From<FieldError> for String {
    fn from(e: FieldError) -> String {
        e.to_string()
    }
}
