"""Analyses of a :class:`~eli_vib.design.Design`: one function per command."""
