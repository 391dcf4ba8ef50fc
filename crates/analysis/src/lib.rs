//! colony-analysis (skeleton; owner fills in).
