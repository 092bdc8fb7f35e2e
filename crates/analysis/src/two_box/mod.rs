//! Two boxes in the paper's (p, θ) parametrisation (section 3.1). Placeholder.
