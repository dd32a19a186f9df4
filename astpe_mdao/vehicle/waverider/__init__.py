"""Waverider forebodies of UCDA (AIAA 2010-1122 section II.A)."""

from astpe_mdao.vehicle.waverider.vwa import VWAAero as VWAAero
from astpe_mdao.vehicle.waverider.vwa import VWAParams as VWAParams
from astpe_mdao.vehicle.waverider.vwa import VWAProperties as VWAProperties
from astpe_mdao.vehicle.waverider.vwa import vwa_aero as vwa_aero
from astpe_mdao.vehicle.waverider.vwa import vwa_design_shock_angle as vwa_design_shock_angle
from astpe_mdao.vehicle.waverider.vwa import vwa_halfspan as vwa_halfspan
from astpe_mdao.vehicle.waverider.vwa import vwa_le_x as vwa_le_x
from astpe_mdao.vehicle.waverider.vwa import vwa_local_wedge_angle as vwa_local_wedge_angle
from astpe_mdao.vehicle.waverider.vwa import vwa_lower_depth as vwa_lower_depth
from astpe_mdao.vehicle.waverider.vwa import vwa_params as vwa_params
from astpe_mdao.vehicle.waverider.vwa import vwa_properties as vwa_properties
from astpe_mdao.vehicle.waverider.vwa import vwa_surface_grid as vwa_surface_grid
from astpe_mdao.vehicle.waverider.vwa import vwa_thickness as vwa_thickness
from astpe_mdao.vehicle.waverider.vwa import vwa_upper_depth as vwa_upper_depth
