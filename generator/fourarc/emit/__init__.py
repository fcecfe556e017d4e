"""Emitters: they format designs and parts as text (reports, JSON, OpenSCAD); no geometry here."""
