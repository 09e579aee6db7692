"""The parts of renderParticles: renderDict, the render window, the scene, the animation."""
