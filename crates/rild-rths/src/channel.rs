//! Typed recorder channels: every loop of the family records its signals under a [`Channel`],
//! and readers ask for a channel, not for a formatted column name. The CSV column name (SI
//! unit in the suffix) is derived from the channel and the structure's DOF labels.

/// One recorded signal. DOF indices count from 0 in the structure's DOF order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Channel {
    /// Time of the sample (s).
    Time,
    /// Ground acceleration (m/s²).
    GroundAcceleration,
    /// Interface displacement the numerical substructure asks for (m).
    TargetDisplacement,
    /// Command sent to the transfer system (m for an actuator or a displacement-controlled
    /// shake table).
    TransferCommand,
    /// Measured interface displacement (m).
    MeasuredDisplacement,
    /// True interface displacement the transfer system imposed (m).
    InterfaceDisplacement,
    /// Interface velocity the specimen sees (m/s).
    InterfaceVelocity,
    /// Interface acceleration the specimen sees (m/s²).
    InterfaceAcceleration,
    /// Force the controller asks for (N, resisting-force convention).
    DesiredForce,
    /// Measured specimen force (N).
    MeasuredForce,
    /// True specimen force (N).
    SpecimenForce,
    /// Device command from the tracking law (V or A, as the law's unit says).
    DeviceCommand,
    /// Coil current of a current-driven damper (A).
    CoilCurrent,
    /// The controller's probe: its tuning frequency or frequency estimate (rad/s).
    ControllerFrequency,
    /// Displacement of a DOF relative to its base (m): the ground, or for a specimen on a shake
    /// table the table.
    Displacement(usize),
    /// Velocity of a DOF relative to its base (m/s).
    Velocity(usize),
    /// Absolute acceleration of a DOF (m/s²).
    AbsoluteAcceleration(usize),
    /// Resisting force of element `i` across its link (N), in the loop's element order.
    ElementForce(usize),
    /// Desired force of element `i`'s controller (N).
    ElementDesiredForce(usize),
    /// Command of element `i`'s device (V or A, as the device's unit).
    ElementCommand(usize),
    /// Tuning frequency or frequency estimate of element `i`'s controller (rad/s).
    ElementFrequency(usize),
    /// Acceleration the shake table is asked to reproduce (m/s²).
    TableTargetAcceleration,
    /// Acceleration the shake table achieved (m/s²).
    TableAcceleration,
    /// Shake-table displacement (m).
    TableDisplacement,
    /// Shake-table velocity (m/s).
    TableVelocity,
    /// Base shear of a specimen on a shake table (N): the force it exerts against the table's
    /// motion, `ιᵀM ẍ_abs`.
    BaseShear,
}

impl Channel {
    /// SI unit of the channel (`"-"` where the unit depends on the device).
    pub fn unit(self) -> &'static str {
        match self {
            Self::Time => "s",
            Self::TargetDisplacement
            | Self::MeasuredDisplacement
            | Self::InterfaceDisplacement
            | Self::Displacement(_)
            | Self::TableDisplacement => "m",
            Self::InterfaceVelocity | Self::Velocity(_) | Self::TableVelocity => "m/s",
            Self::GroundAcceleration
            | Self::InterfaceAcceleration
            | Self::AbsoluteAcceleration(_)
            | Self::TableTargetAcceleration
            | Self::TableAcceleration => "m/s²",
            Self::DesiredForce
            | Self::MeasuredForce
            | Self::SpecimenForce
            | Self::ElementForce(_)
            | Self::ElementDesiredForce(_)
            | Self::BaseShear => "N",
            Self::CoilCurrent => "A",
            Self::ControllerFrequency | Self::ElementFrequency(_) => "rad/s",
            Self::TransferCommand | Self::DeviceCommand | Self::ElementCommand(_) => "-",
        }
    }

    /// Column name with its unit suffix (`x_3_m`, `a_abs_roof_m_per_s2`, `desired_force_n`);
    /// `dof_labels` name the DOFs (a DOF without a label is named by its index).
    ///
    /// ```
    /// use rild_rths::channel::Channel;
    /// let labels = ["0".to_owned(), "roof".to_owned()];
    /// assert_eq!(Channel::AbsoluteAcceleration(1).column_name(&labels), "a_abs_roof_m_per_s2");
    /// assert_eq!(Channel::DesiredForce.column_name(&labels), "desired_force_n");
    /// assert_eq!(Channel::ElementForce(2).column_name(&labels), "element_2_force_n");
    /// ```
    pub fn column_name(self, dof_labels: &[String]) -> String {
        let label = |i: usize| dof_labels.get(i).cloned().unwrap_or_else(|| i.to_string());
        match self {
            Self::Time => "time_s".into(),
            Self::GroundAcceleration => "ground_accel_m_per_s2".into(),
            Self::TargetDisplacement => "target_m".into(),
            Self::TransferCommand => "command".into(),
            Self::MeasuredDisplacement => "measured_m".into(),
            Self::InterfaceDisplacement => "interface_displacement_m".into(),
            Self::InterfaceVelocity => "specimen_velocity_m_per_s".into(),
            Self::InterfaceAcceleration => "specimen_accel_m_per_s2".into(),
            Self::DesiredForce => "desired_force_n".into(),
            Self::MeasuredForce => "measured_force_n".into(),
            Self::SpecimenForce => "specimen_force_n".into(),
            Self::DeviceCommand => "device_command".into(),
            Self::CoilCurrent => "coil_current_a".into(),
            Self::ControllerFrequency => "controller_frequency_rad_per_s".into(),
            Self::Displacement(i) => format!("x_{}_m", label(i)),
            Self::Velocity(i) => format!("v_{}_m_per_s", label(i)),
            Self::AbsoluteAcceleration(i) => format!("a_abs_{}_m_per_s2", label(i)),
            Self::ElementForce(i) => format!("element_{i}_force_n"),
            Self::ElementDesiredForce(i) => format!("element_{i}_desired_force_n"),
            Self::ElementCommand(i) => format!("element_{i}_command"),
            Self::ElementFrequency(i) => format!("element_{i}_frequency_rad_per_s"),
            Self::TableTargetAcceleration => "table_target_accel_m_per_s2".into(),
            Self::TableAcceleration => "table_accel_m_per_s2".into(),
            Self::TableDisplacement => "table_displacement_m".into(),
            Self::TableVelocity => "table_velocity_m_per_s".into(),
            Self::BaseShear => "base_shear_n".into(),
        }
    }
}
