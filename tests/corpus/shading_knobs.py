"""Shading constants off their defaults: normal eps, shadow k/steps/steps size, AO, gamma."""

import sdfray as sr

shapes = (
    sr.sphere(0.7).translate(x=-0.7, y=-0.3).material(color="#d9772b")
    | sr.box(0.9).rotate(30, "y").translate(x=0.8, y=-0.55).material(color="#2a9d8f")
    | sr.plane(y=-1).material(color="#b8b4ac")
)
shading = sr.Shading(
    normal_eps=0.004,
    shadow_k=3.0,
    shadow_steps=40,
    shadow_min_step=0.03,
    shadow_max_step=0.25,
    ao_samples=7,
    ao_step=0.08,
    ao_strength=2.0,
    gamma=1.8,
    max_steps=128,
)
scene = sr.Scene(
    shapes,
    shading=shading,
    fog=sr.Fog(density=0.04, color=(0.9, 0.85, 0.8)),
    background=(0.3, 0.35, 0.45),
)
