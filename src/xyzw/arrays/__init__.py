"""The operations on plain arrays: ``linalg`` (``(..., n, n)`` matrices), ``vec`` (``(..., 3)`` vectors) and
``basis`` (bases and linear independence)."""
