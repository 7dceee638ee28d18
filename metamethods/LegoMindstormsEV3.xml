<?xml version="1.0" encoding="UTF-8"?>
<!--
  LEGO Mindstorms EV3 running ev3dev, programmed with python-ev3dev2.

  The generated program runs on the brick's own Python (3.5 on ev3dev-stretch),
  so the code here uses nothing newer. Devices are opened on first use, so a
  program needs only the sensors it reads. Every configuration of this kind
  assigns the ports and calibration constants named below.
-->
<robot-kind name="LegoMindstormsEV3" target="python_ev3">
  <doc>LEGO Mindstorms EV3 brick (ev3dev, python-ev3dev2) with two large motors and touch, ultrasonic, gyro and colour sensors</doc>
  <import names="sleep">time</import>
  <import names="MoveTank, SpeedPercent">ev3dev2.motor</import>
  <import names="ColorSensor, GyroSensor, TouchSensor, UltrasonicSensor">ev3dev2.sensor.lego</import>

  <globals><![CDATA[
    # Devices, opened on first use; sensor values as of the last ReadSensors().
    _tank = None
    _devices = {}
    touched = False
    distance_cm = 255
  ]]></globals>

  <main><![CDATA[
    def main():
        setup()
        try:
            while True:
                loop()
        except KeyboardInterrupt:
            pass
        finally:
            # never leave the motors running when the program ends
            if _tank is not None:
                _tank.off()


    if __name__ == "__main__":
        main()
  ]]></main>

  <helper name="tank"><![CDATA[
    def tank():
        global _tank
        if _tank is None:
            _tank = MoveTank(LEFT_MOTOR_PORT, RIGHT_MOTOR_PORT)
        return _tank
  ]]></helper>

  <helper name="sensor"><![CDATA[
    def sensor(kind, port):
        if port not in _devices:
            _devices[port] = kind(port)
        return _devices[port]
  ]]></helper>

  <helper name="drive"><![CDATA[
    def drive(left_percent, right_percent, ms):
        tank().on(SpeedPercent(left_percent), SpeedPercent(right_percent))
        sleep(ms / 1000.0)
        tank().off()
  ]]></helper>

  <helper name="turn_time"><![CDATA[
    def turn_time(degrees):
        return degrees * TURN_MS_PER_90_DEGREES / 90.0
  ]]></helper>

  <metamethod name="ReadSensors">
    <doc>Read the touch and ultrasonic sensors; Touching*() and Seeing*() report what was read here.</doc>
    <body><![CDATA[
      global touched, distance_cm
      touched = sensor(TouchSensor, TOUCH_PORT).is_pressed
      distance_cm = sensor(UltrasonicSensor, ULTRASONIC_PORT).distance_centimeters
    ]]></body>
  </metamethod>

  <metamethod name="Touching" returns="boolean">
    <doc>True when the touch sensor was pressed at the last ReadSensors().</doc>
    <body>return touched</body>
  </metamethod>

  <metamethod name="TouchingBoth" returns="boolean">
    <doc>Same as Touching(): this robot has one touch sensor across its front.</doc>
    <body>return touched</body>
  </metamethod>

  <metamethod name="TouchingLeft" returns="boolean">
    <doc>Same as Touching(): this robot has one touch sensor across its front.</doc>
    <body>return touched</body>
  </metamethod>

  <metamethod name="TouchingRight" returns="boolean">
    <doc>Same as Touching(): this robot has one touch sensor across its front.</doc>
    <body>return touched</body>
  </metamethod>

  <metamethod name="Seeing" returns="boolean">
    <doc>True when the ultrasonic sensor saw an object closer than SEEING_DISTANCE_CM at the last ReadSensors().</doc>
    <body>return distance_cm &lt; SEEING_DISTANCE_CM</body>
  </metamethod>

  <metamethod name="SeeingBoth" returns="boolean">
    <doc>Same as Seeing(): this robot has one ultrasonic sensor.</doc>
    <body>return distance_cm &lt; SEEING_DISTANCE_CM</body>
  </metamethod>

  <metamethod name="SeeingLeft" returns="boolean">
    <doc>Same as Seeing(): this robot has one ultrasonic sensor.</doc>
    <body>return distance_cm &lt; SEEING_DISTANCE_CM</body>
  </metamethod>

  <metamethod name="SeeingRight" returns="boolean">
    <doc>Same as Seeing(): this robot has one ultrasonic sensor.</doc>
    <body>return distance_cm &lt; SEEING_DISTANCE_CM</body>
  </metamethod>

  <metamethod name="Distance" returns="int">
    <doc>Distance in centimetres to the nearest object, as of the last ReadSensors().</doc>
    <body>return int(distance_cm)</body>
  </metamethod>

  <metamethod name="Heading" returns="int">
    <doc>Gyro angle in degrees since the program started (clockwise is positive).</doc>
    <body>return sensor(GyroSensor, GYRO_PORT).angle</body>
  </metamethod>

  <metamethod name="Brightness" returns="int">
    <doc>Reflected light intensity seen by the colour sensor, 0 to 100.</doc>
    <body>return sensor(ColorSensor, COLOR_PORT).reflected_light_intensity</body>
  </metamethod>

  <metamethod name="MoveForward">
    <doc>Drive forward for time milliseconds.</doc>
    <param name="time" type="int"/>
    <body>drive(DRIVE_SPEED_PERCENT, DRIVE_SPEED_PERCENT, time)</body>
  </metamethod>

  <metamethod name="MoveBackward">
    <doc>Drive backward for time milliseconds.</doc>
    <param name="time" type="int"/>
    <body>drive(-DRIVE_SPEED_PERCENT, -DRIVE_SPEED_PERCENT, time)</body>
  </metamethod>

  <metamethod name="TurnLeft">
    <doc>Pivot left (counter-clockwise) on the spot by about degrees degrees.</doc>
    <param name="degrees" type="int"/>
    <body>drive(-DRIVE_SPEED_PERCENT, DRIVE_SPEED_PERCENT, turn_time(degrees))</body>
  </metamethod>

  <metamethod name="TurnRight">
    <doc>Pivot right (clockwise) on the spot by about degrees degrees.</doc>
    <param name="degrees" type="int"/>
    <body>drive(DRIVE_SPEED_PERCENT, -DRIVE_SPEED_PERCENT, turn_time(degrees))</body>
  </metamethod>

  <metamethod name="Idle">
    <doc>Stand still, motors braked, for time milliseconds.</doc>
    <param name="time" type="int"/>
    <body><![CDATA[
      tank().off(brake=True)
      sleep(time / 1000.0)
    ]]></body>
  </metamethod>

  <metamethod name="Delay">
    <doc>Wait time milliseconds, leaving the motors as they are.</doc>
    <param name="time" type="int"/>
    <body>sleep(time / 1000.0)</body>
  </metamethod>

  <metamethod name="Log">
    <doc>Print a line of text on the brick's console (stdout).</doc>
    <param name="text" type="string"/>
    <body>print(text)</body>
  </metamethod>
</robot-kind>
