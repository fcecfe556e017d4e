"""Hypothesis strategies for valid designs."""

from hypothesis import strategies as st


@st.composite
def cam_inputs(draw):
    """(df, zc, zf, lambda) across the schema's useful range with delta > 0."""
    zf = draw(st.integers(40, 200))
    zc = zf + draw(st.sampled_from([2, 4]))
    lam = draw(st.floats(0.98, 1.02))
    if lam * zc / zf <= 1.0 + 1e-6:
        lam = (1.0 + 1e-3) * zf / zc
    df = draw(st.floats(30.0, 200.0))
    return df, zc, zf, lam
