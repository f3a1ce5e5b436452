//! Lesson links, in the page's fragment as scene links are: `#lesson=paper&step=3`
//! opens bundled lesson `paper` at its third step (steps count from 1 in a
//! link, as "step 3 of 8" does); a lesson built on the page travels whole,
//! `#lesson=L1.…&step=1`, where `…` is its compact JSON deflated and written
//! in base64url, as scene links are (`crate::formats::share`).

use super::{bundled, Lesson, LessonFile};
use crate::formats::share::{base64url_decode, base64url_encode, MAX_PAYLOAD};

/// The fragment key that names the lesson.
pub const LESSON_KEY: &str = "lesson";
/// The fragment key of the step, counted from 1.
pub const STEP_KEY: &str = "step";
/// The prefix of a lesson carried whole in its link.
pub const PACKED_PREFIX: &str = "L1.";

/// What a link names: a bundled lesson, or a whole lesson file.
#[derive(Clone, Debug, PartialEq)]
pub enum LinkLesson {
    /// A bundled lesson, by name.
    Bundled(String),
    /// A lesson carried in the link.
    Packed(LessonFile),
}

/// The fragment (no `#`) that opens `lesson` at step `step` (from 0).
pub fn encode(lesson: &LinkLesson, step: usize) -> String {
    let value = match lesson {
        LinkLesson::Bundled(name) => name.clone(),
        LinkLesson::Packed(file) => {
            let json = serde_json::to_string(file).unwrap_or_default();
            let packed = miniz_oxide::deflate::compress_to_vec(json.as_bytes(), 9);
            format!("{PACKED_PREFIX}{}", base64url_encode(&packed))
        }
    };
    format!("{LESSON_KEY}={value}&{STEP_KEY}={}", step + 1)
}

/// Whether `fragment` (with or without `#`, or a whole URL) is a lesson link.
pub fn is_lesson_link(fragment: &str) -> bool {
    body(fragment).starts_with(&format!("{LESSON_KEY}="))
}

fn body(fragment: &str) -> &str {
    let s = fragment.trim();
    s.find('#').map_or(s, |i| &s[i + 1..])
}

/// Reads a lesson link: the lesson (validated), what it names, and the step
/// (from 0). Every failure says what is wrong with the link.
pub fn decode(fragment: &str) -> Result<(Lesson, LinkLesson, usize), String> {
    let (mut name, mut step) = (None, None);
    for part in body(fragment).split('&').filter(|p| !p.is_empty()) {
        match part.split_once('=') {
            Some((LESSON_KEY, v)) => name = Some(v),
            Some((STEP_KEY, v)) => step = Some(v),
            _ => {
                return Err(format!(
                    "the lesson link has a part {part:?} that is neither {LESSON_KEY}= nor {STEP_KEY}="
                ))
            }
        }
    }
    let name = name.filter(|n| !n.is_empty()).ok_or("the lesson link names no lesson (lesson=…)")?;
    let which = match name.strip_prefix(PACKED_PREFIX) {
        Some(packed) => LinkLesson::Packed(unpack(packed)?),
        None => LinkLesson::Bundled(name.to_string()),
    };
    let lesson = match &which {
        LinkLesson::Bundled(n) => bundled::load(n),
        LinkLesson::Packed(file) => {
            Lesson::from_file(file.clone()).map_err(|e| format!("the link's lesson is invalid: {e}"))
        }
    }?;
    let k = match step {
        None => 0,
        Some(s) => {
            let n: usize = s.parse().map_err(|_| format!("step {s:?} is not a step number (1, 2, …)"))?;
            let of = lesson.steps();
            if n == 0 || n > of {
                return Err(format!("step {n}: the lesson has steps 1 to {of}"));
            }
            n - 1
        }
    };
    Ok((lesson, which, k))
}

fn unpack(packed: &str) -> Result<LessonFile, String> {
    let bytes = base64url_decode(packed).map_err(|e| format!("the lesson link is damaged: {e}"))?;
    let json = miniz_oxide::inflate::decompress_to_vec_with_limit(&bytes, MAX_PAYLOAD).map_err(|_| {
        "the lesson link is damaged: its compressed lesson does not unpack (was it cut short?)".to_string()
    })?;
    let text = String::from_utf8(json).map_err(|_| "the lesson link is damaged: the lesson is not UTF-8 text")?;
    crate::formats::scenario::parse_json::<LessonFile>(&text).map_err(|e| format!("the link's lesson is invalid: {e}"))
}
