//! cordon laboratory: figures.
