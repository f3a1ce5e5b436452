//! (being written: see the page issue)
