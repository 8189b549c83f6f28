//! Convergence figures (SVG and PNG).
//! STUB: the experiment work replaces this file.
