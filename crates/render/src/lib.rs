//! colony-render (skeleton; owner fills in).
