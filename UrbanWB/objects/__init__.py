"""Document-object proxies. Saved documents record these class paths: never move them."""
