# A run with the one-origin MSD (centre of mass removed), printed every msd_every steps.
include ${dir}/in.agitated
compute msd all msd com yes
compute ke all ke
variable T2d equal c_ke/atoms
thermo_style custom step time v_T2d press c_msd[4]
thermo ${msd_every}
run ${steps}
