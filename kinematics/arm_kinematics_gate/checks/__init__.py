"""The arm checks this package ships, run by pytest in the host repository (see ``plugin``).

``test_*.py`` modules are the checks; ``strategies``, ``solvers`` and ``tolerances`` hold what
they share (and what this project's own tests reuse); ``profiles`` the hypothesis settings.
"""
