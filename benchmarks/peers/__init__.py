"""Peers that sdfray is measured against: the chapter scene written by hand."""
