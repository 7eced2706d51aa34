// The physical ranges of what config files, scenarios and load sets may describe, in one place.
// Wide enough for any wheeled ground vehicle this package models (the shipped SGV is 82 kg with
// 0.1 m wheels and 20 N·m motors), narrow enough that a typo (1e20 kg, a 1e300 m wheel) is an
// error naming the field instead of an ODE assertion or a diverging simulation later.
#pragma once

namespace edwa::physical_range {

constexpr double kMinVehicleMassKg = 1.0;
constexpr double kMaxVehicleMassKg = 5000.0;  // a large AGV; the simulator's 1 kg wheels stay stable
constexpr double kMaxPayloadKg = 2000.0;       // all boxes of one load set together
constexpr double kMaxSizeM = 10.0;             // body, deck and box dimensions, heights
constexpr double kMinWheelRadiusM = 0.01;
constexpr double kMaxWheelRadiusM = 1.0;
constexpr double kMaxHalfTrackM = 5.0;
constexpr double kMaxTorqueNm = 1.0e4;         // per motor, at the wheel
constexpr double kMaxTorqueConstantNmPerA = 100.0;
constexpr double kMaxWindingResistanceOhm = 100.0;
constexpr double kMaxPowerW = 1.0e5;           // idle power per motor
constexpr double kMaxVoltageV = 1000.0;
constexpr double kMaxCapacityAh = 1.0e5;
// Odometry beyond these is a fault of the driver or the message, not a motion of a ground vehicle.
constexpr double kMaxOdometrySpeedMps = 20.0;
constexpr double kMaxOdometryTurnRateRps = 50.0;
// A map's origin lies within this of the frame's origin (m): a site, not a planet.
constexpr double kMaxMapCoordinateM = 1.0e6;
// A box's bottom rests on the deck or on the top of a box below it, within this (m).
constexpr double kRestingToleranceM = 1e-3;

}  // namespace edwa::physical_range
