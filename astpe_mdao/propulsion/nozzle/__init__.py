"""Scramjet nozzle of UCDA (AIAA 2010-1122 sec. II, "Nozzle"): planar method of characteristics
for the frozen, irrotational combustor exhaust. Plain numpy, complex-step safe, no OpenMDAO."""

from astpe_mdao.propulsion.nozzle.analysis import WallNozzleFlow as WallNozzleFlow
from astpe_mdao.propulsion.nozzle.analysis import piecewise_linear_wall as piecewise_linear_wall
from astpe_mdao.propulsion.nozzle.analysis import wall_nozzle_flow as wall_nozzle_flow
from astpe_mdao.propulsion.nozzle.moc import MOCMesh as MOCMesh
from astpe_mdao.propulsion.nozzle.moc import NozzleFlow as NozzleFlow
from astpe_mdao.propulsion.nozzle.moc import line_fluxes as line_fluxes
from astpe_mdao.propulsion.nozzle.moc import minimum_length_nozzle as minimum_length_nozzle
from astpe_mdao.propulsion.nozzle.moc import throat_fluxes as throat_fluxes
from astpe_mdao.propulsion.nozzle.moc import truncate_nozzle as truncate_nozzle
from astpe_mdao.propulsion.nozzle.moc import wall_axial_force as wall_axial_force
from astpe_mdao.propulsion.nozzle.sern import SernFlow as SernFlow
from astpe_mdao.propulsion.nozzle.sern import SernMesh as SernMesh
from astpe_mdao.propulsion.nozzle.sern import sern_flow as sern_flow
from astpe_mdao.propulsion.nozzle.sern import straight_ramp as straight_ramp
