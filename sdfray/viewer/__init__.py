"""The browser runtime: `sdfray view` (server.py), its controls panel (controls.py) and the
page itself (static/). The page runs the same GLSL library with the same uniforms as the
headless renderer."""
