"""Report sections, one per capability; each returns a :class:`~singletrack.report.document.Section`."""
