"""Part-guided grasp diffusion on SE(3) (core, no rclpy).

API for the grasp_generator node::

    model = load_generator(path, device)          # FileNotFoundError names the make command
    cands = generate(model, object_cloud, part_cloud_or_None, num_samples, seed, device)
    # -> Candidates(poses (N,4,4), widths (N,), global_energy (N,), part_energy (N,)), best first
    cands.disc_score                              # on-generator discriminator P(success), NaN without one

Bad clouds raise CloudError (a ValueError) subclasses whose ``status_name`` names the
grasp_nodes.status.Status to answer with. See docs/diffusion.md.
"""
from .model import GraspEnergyModel, load_generator
from .sampler import (Candidates, CloudError, EmptyCloudError, NonFiniteCloudError,
                      PartNotOnObjectError, SamplerConfig, generate)

__all__ = ["GraspEnergyModel", "load_generator", "generate", "Candidates", "SamplerConfig",
           "CloudError", "EmptyCloudError", "NonFiniteCloudError", "PartNotOnObjectError"]
