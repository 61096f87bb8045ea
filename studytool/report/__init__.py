"""Tables and figures built from results (the numeric core never imports this package)."""
