<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="QslsUdeController" guid="{2e1a31ef-285f-18e9-3df4-3232d7bffb3b}" description="UDE-based robust controller for a quadrotor with a cable-slung load: measured load and quadrotor states in, thrust and body-rate command out" generationTool="qsls-fmu 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="QslsUdeController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="m/s3"><BaseUnit m="1" s="-3"/></Unit>
    <Unit name="m/s4"><BaseUnit m="1" s="-4"/></Unit>
    <Unit name="m/s5"><BaseUnit m="1" s="-5"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="kg/m"><BaseUnit kg="1" m="-1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="N/m"><BaseUnit kg="1" s="-2"/></Unit>
    <Unit name="N.s/m"><BaseUnit kg="1" s="-1"/></Unit>
    <Unit name="N.s"><BaseUnit kg="1" m="1" s="-1"/></Unit>
    <Unit name="Hz"><BaseUnit s="-1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
    <Unit name="rad/s2"><BaseUnit s="-2" rad="1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="InvalidInput">
      <Enumeration>
        <Item name="error" value="0" description="fmi2DoStep returns fmi2Discard"/>
        <Item name="hold" value="1" description="the sample keeps the previous command and counts in diagnostics.held_samples"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="ReferenceSource">
      <Enumeration>
        <Item name="builtin" value="0" description="the built-in trajectory (trajectory.*)"/>
        <Item name="inputs" value="1" description="the reference.* inputs"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="TrajectoryKind">
      <Enumeration>
        <Item name="hover" value="0" description="hover at the offset"/>
        <Item name="line" value="1" description="the line offset + velocity t"/>
        <Item name="lissajous" value="2" description="the spherical Lissajous (26) at the speed, plus the offset"/>
        <Item name="figure-eight" value="3" description="the Sec. VII-B4 curve at the speed, plus the offset"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="DerivativeModel">
      <Enumeration>
        <Item name="disturbance-aware" value="0" description="exact derivatives along the disturbance-aware closed-loop model (filters gains.k_x, gains.k_y)"/>
        <Item name="paper-nominal" value="1" description="the paper's nominal definition (unstable, for comparison)"/>
        <Item name="numerical" value="2" description="backward differences low-passed at options.numdiff_cutoff_hz (the ude-numdiff baseline)"/>
        <Item name="disturbance-free" value="3" description="exact derivatives along the disturbance-free closed-loop model"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="GainSchedule">
      <Enumeration>
        <Item name="actuation-delay" value="0" description="the inner loops' gains scaled by min(1, tau_ref/(h/2 + tau_a)) from the declared control period and actuator lag"/>
        <Item name="fixed" value="1" description="the gains as given"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="CableLengthSource">
      <Enumeration>
        <Item name="measured" value="0" description="the filtered distance between the measured positions, the told length as start and fallback"/>
        <Item name="told" value="1" description="the told model.ell throughout"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="LoadMassSource">
      <Enumeration>
        <Item name="estimated" value="0" description="estimated online from the measured motion and the delivered thrust, from the told model.m_l, each change handed over to the load UDEs"/>
        <Item name="told" value="1" description="the told model.m_l throughout"/>
        <Item name="estimated-no-handover" value="2" description="estimated online, without handing its changes over to the load UDEs"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="AttitudePrediction">
      <Enumeration>
        <Item name="rate-loop" value="0" description="the measured attitude turned by the rotation the declared rate loop and motors still owe the held commands"/>
        <Item name="off" value="1" description="the measured attitude"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="VelocityEstimate">
      <Enumeration>
        <Item name="observer" value="0" description="the declared velocity filter run on the measured positions with the law's estimated accelerations (no filter lag); its jumps (strikes) kept out of the UDEs"/>
        <Item name="measured" value="1" description="the measured velocities"/>
        <Item name="observer-jumps-in-udes" value="2" description="the observer, its jumps fed to the UDEs as a disturbance"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="CableFeedforward">
      <Enumeration>
        <Item name="unit" value="0" description="coefficient 1 of n_d in W, as the Lyapunov derivative (17) implies"/>
        <Item name="k-n" value="1" description="coefficient k_n of n_d in W, as (20) prints"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="LawKind">
      <Enumeration>
        <Item name="ude" value="0" description="the UDE law of Sec. IV, derivatives along options.derivatives (default disturbance-aware)"/>
        <Item name="ude-disturbance-free" value="1" description="the UDE law, derivatives along the disturbance-free model"/>
        <Item name="nominal" value="2" description="the same backstepping law without any UDE (k_L = k_C = k_X = k_Y = 0)"/>
        <Item name="ude-numdiff" value="3" description="the UDE law with numerically differentiated F_xd, omega_d, r_d, as [29] does"/>
        <Item name="ude-paper" value="4" description="the UDE law with the paper's printed derivative definition (unstable)"/>
        <Item name="geometric" value="5" description="the geometric controller of Sreenath, Lee and Kumar, CDC 2013 (geometric.*)"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Life-cycle events: initialisation, reset, termination"/>
    <Category name="logStatusWarning" description="Calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Calls that return fmi2Discard (always logged)"/>
    <Category name="logStatusError" description="Calls that return fmi2Error (always logged)"/>
    <Category name="logCalls" description="Every FMI call with its arguments"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="60" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 --><ScalarVariable name="load.position[1]" valueReference="0" causality="input" variability="continuous" description="Load position p_L, inertial frame, e3 down, component 1">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 --><ScalarVariable name="load.position[2]" valueReference="1" causality="input" variability="continuous" description="Load position p_L, inertial frame, e3 down, component 2">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 --><ScalarVariable name="load.position[3]" valueReference="2" causality="input" variability="continuous" description="Load position p_L, inertial frame, e3 down, component 3">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 4 --><ScalarVariable name="load.velocity[1]" valueReference="3" causality="input" variability="continuous" description="Load velocity v_L, inertial frame, e3 down, component 1">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 5 --><ScalarVariable name="load.velocity[2]" valueReference="4" causality="input" variability="continuous" description="Load velocity v_L, inertial frame, e3 down, component 2">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 6 --><ScalarVariable name="load.velocity[3]" valueReference="5" causality="input" variability="continuous" description="Load velocity v_L, inertial frame, e3 down, component 3">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 7 --><ScalarVariable name="quad.position[1]" valueReference="6" causality="input" variability="continuous" description="Quadrotor position p_Q (centre of mass), inertial frame, e3 down, component 1">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 8 --><ScalarVariable name="quad.position[2]" valueReference="7" causality="input" variability="continuous" description="Quadrotor position p_Q (centre of mass), inertial frame, e3 down, component 2">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 9 --><ScalarVariable name="quad.position[3]" valueReference="8" causality="input" variability="continuous" description="Quadrotor position p_Q (centre of mass), inertial frame, e3 down, component 3">
      <Real unit="m" start="-0.6"/>
    </ScalarVariable>
    <!-- index 10 --><ScalarVariable name="quad.velocity[1]" valueReference="9" causality="input" variability="continuous" description="Quadrotor velocity v_Q, inertial frame, e3 down, component 1">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 11 --><ScalarVariable name="quad.velocity[2]" valueReference="10" causality="input" variability="continuous" description="Quadrotor velocity v_Q, inertial frame, e3 down, component 2">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 12 --><ScalarVariable name="quad.velocity[3]" valueReference="11" causality="input" variability="continuous" description="Quadrotor velocity v_Q, inertial frame, e3 down, component 3">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 13 --><ScalarVariable name="quad.attitude[1]" valueReference="12" causality="input" variability="continuous" description="Quadrotor attitude quaternion [w, x, y, z], body to inertial, component 1">
      <Real start="1.0"/>
    </ScalarVariable>
    <!-- index 14 --><ScalarVariable name="quad.attitude[2]" valueReference="13" causality="input" variability="continuous" description="Quadrotor attitude quaternion [w, x, y, z], body to inertial, component 2">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- index 15 --><ScalarVariable name="quad.attitude[3]" valueReference="14" causality="input" variability="continuous" description="Quadrotor attitude quaternion [w, x, y, z], body to inertial, component 3">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- index 16 --><ScalarVariable name="quad.attitude[4]" valueReference="15" causality="input" variability="continuous" description="Quadrotor attitude quaternion [w, x, y, z], body to inertial, component 4">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- index 17 --><ScalarVariable name="reference.position[1]" valueReference="16" causality="input" variability="continuous" description="External load reference: time derivative 0 of p_d (used when reference.source = inputs), inertial frame, e3 down, component 1">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 18 --><ScalarVariable name="reference.position[2]" valueReference="17" causality="input" variability="continuous" description="External load reference: time derivative 0 of p_d (used when reference.source = inputs), inertial frame, e3 down, component 2">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 19 --><ScalarVariable name="reference.position[3]" valueReference="18" causality="input" variability="continuous" description="External load reference: time derivative 0 of p_d (used when reference.source = inputs), inertial frame, e3 down, component 3">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 20 --><ScalarVariable name="reference.velocity[1]" valueReference="19" causality="input" variability="continuous" description="External load reference: time derivative 1 of p_d (used when reference.source = inputs), inertial frame, e3 down, component 1">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 21 --><ScalarVariable name="reference.velocity[2]" valueReference="20" causality="input" variability="continuous" description="External load reference: time derivative 1 of p_d (used when reference.source = inputs), inertial frame, e3 down, component 2">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 22 --><ScalarVariable name="reference.velocity[3]" valueReference="21" causality="input" variability="continuous" description="External load reference: time derivative 1 of p_d (used when reference.source = inputs), inertial frame, e3 down, component 3">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 23 --><ScalarVariable name="reference.acceleration[1]" valueReference="22" causality="input" variability="continuous" description="External load reference: time derivative 2 of p_d (used when reference.source = inputs), inertial frame, e3 down, component 1">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 24 --><ScalarVariable name="reference.acceleration[2]" valueReference="23" causality="input" variability="continuous" description="External load reference: time derivative 2 of p_d (used when reference.source = inputs), inertial frame, e3 down, component 2">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 25 --><ScalarVariable name="reference.acceleration[3]" valueReference="24" causality="input" variability="continuous" description="External load reference: time derivative 2 of p_d (used when reference.source = inputs), inertial frame, e3 down, component 3">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 26 --><ScalarVariable name="reference.jerk[1]" valueReference="25" causality="input" variability="continuous" description="External load reference: time derivative 3 of p_d (used when reference.source = inputs), inertial frame, e3 down, component 1">
      <Real unit="m/s3" start="0.0"/>
    </ScalarVariable>
    <!-- index 27 --><ScalarVariable name="reference.jerk[2]" valueReference="26" causality="input" variability="continuous" description="External load reference: time derivative 3 of p_d (used when reference.source = inputs), inertial frame, e3 down, component 2">
      <Real unit="m/s3" start="0.0"/>
    </ScalarVariable>
    <!-- index 28 --><ScalarVariable name="reference.jerk[3]" valueReference="27" causality="input" variability="continuous" description="External load reference: time derivative 3 of p_d (used when reference.source = inputs), inertial frame, e3 down, component 3">
      <Real unit="m/s3" start="0.0"/>
    </ScalarVariable>
    <!-- index 29 --><ScalarVariable name="reference.snap[1]" valueReference="28" causality="input" variability="continuous" description="External load reference: time derivative 4 of p_d (used when reference.source = inputs), inertial frame, e3 down, component 1">
      <Real unit="m/s4" start="0.0"/>
    </ScalarVariable>
    <!-- index 30 --><ScalarVariable name="reference.snap[2]" valueReference="29" causality="input" variability="continuous" description="External load reference: time derivative 4 of p_d (used when reference.source = inputs), inertial frame, e3 down, component 2">
      <Real unit="m/s4" start="0.0"/>
    </ScalarVariable>
    <!-- index 31 --><ScalarVariable name="reference.snap[3]" valueReference="30" causality="input" variability="continuous" description="External load reference: time derivative 4 of p_d (used when reference.source = inputs), inertial frame, e3 down, component 3">
      <Real unit="m/s4" start="0.0"/>
    </ScalarVariable>
    <!-- index 32 --><ScalarVariable name="reference.crackle[1]" valueReference="31" causality="input" variability="continuous" description="External load reference: time derivative 5 of p_d (used when reference.source = inputs), inertial frame, e3 down, component 1">
      <Real unit="m/s5" start="0.0"/>
    </ScalarVariable>
    <!-- index 33 --><ScalarVariable name="reference.crackle[2]" valueReference="32" causality="input" variability="continuous" description="External load reference: time derivative 5 of p_d (used when reference.source = inputs), inertial frame, e3 down, component 2">
      <Real unit="m/s5" start="0.0"/>
    </ScalarVariable>
    <!-- index 34 --><ScalarVariable name="reference.crackle[3]" valueReference="33" causality="input" variability="continuous" description="External load reference: time derivative 5 of p_d (used when reference.source = inputs), inertial frame, e3 down, component 3">
      <Real unit="m/s5" start="0.0"/>
    </ScalarVariable>
    <!-- index 35 --><ScalarVariable name="command.thrust" valueReference="34" causality="output" variability="discrete" initial="calculated" description="Collective thrust T along -R e3, eq (6)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 36 --><ScalarVariable name="command.body_rates[1]" valueReference="35" causality="output" variability="discrete" initial="calculated" description="Body angular velocity command omega_Q, body frame, eq (21), component 1">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 37 --><ScalarVariable name="command.body_rates[2]" valueReference="36" causality="output" variability="discrete" initial="calculated" description="Body angular velocity command omega_Q, body frame, eq (21), component 2">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 38 --><ScalarVariable name="command.body_rates[3]" valueReference="37" causality="output" variability="discrete" initial="calculated" description="Body angular velocity command omega_Q, body frame, eq (21), component 3">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 39 --><ScalarVariable name="diagnostics.e_p[1]" valueReference="38" causality="output" variability="discrete" initial="calculated" description="Load position error e_p = p_L - p_d, inertial frame, e3 down, component 1">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 40 --><ScalarVariable name="diagnostics.e_p[2]" valueReference="39" causality="output" variability="discrete" initial="calculated" description="Load position error e_p = p_L - p_d, inertial frame, e3 down, component 2">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 41 --><ScalarVariable name="diagnostics.e_p[3]" valueReference="40" causality="output" variability="discrete" initial="calculated" description="Load position error e_p = p_L - p_d, inertial frame, e3 down, component 3">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 42 --><ScalarVariable name="diagnostics.e_p_norm" valueReference="41" causality="output" variability="discrete" initial="calculated" description="Load position error norm |e_p|">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 43 --><ScalarVariable name="diagnostics.delta_l_hat[1]" valueReference="42" causality="output" variability="discrete" initial="calculated" description="Load UDE estimate of Delta_L, eq (14) (the UDE laws; 0 under the geometric law, which has no estimator), component 1">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 44 --><ScalarVariable name="diagnostics.delta_l_hat[2]" valueReference="43" causality="output" variability="discrete" initial="calculated" description="Load UDE estimate of Delta_L, eq (14) (the UDE laws; 0 under the geometric law, which has no estimator), component 2">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 45 --><ScalarVariable name="diagnostics.delta_l_hat[3]" valueReference="44" causality="output" variability="discrete" initial="calculated" description="Load UDE estimate of Delta_L, eq (14) (the UDE laws; 0 under the geometric law, which has no estimator), component 3">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 46 --><ScalarVariable name="diagnostics.delta_c_hat[1]" valueReference="45" causality="output" variability="discrete" initial="calculated" description="Cable UDE estimate of Delta_C (the UDE laws; 0 under the geometric law), component 1">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 47 --><ScalarVariable name="diagnostics.delta_c_hat[2]" valueReference="46" causality="output" variability="discrete" initial="calculated" description="Cable UDE estimate of Delta_C (the UDE laws; 0 under the geometric law), component 2">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 48 --><ScalarVariable name="diagnostics.delta_c_hat[3]" valueReference="47" causality="output" variability="discrete" initial="calculated" description="Cable UDE estimate of Delta_C (the UDE laws; 0 under the geometric law), component 3">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 49 --><ScalarVariable name="diagnostics.n_d[1]" valueReference="48" causality="output" variability="discrete" initial="calculated" description="Desired cable direction: n_d = F_xd/|F_xd| under the UDE laws, -q_c under the geometric law, component 1">
      <Real/>
    </ScalarVariable>
    <!-- index 50 --><ScalarVariable name="diagnostics.n_d[2]" valueReference="49" causality="output" variability="discrete" initial="calculated" description="Desired cable direction: n_d = F_xd/|F_xd| under the UDE laws, -q_c under the geometric law, component 2">
      <Real/>
    </ScalarVariable>
    <!-- index 51 --><ScalarVariable name="diagnostics.n_d[3]" valueReference="50" causality="output" variability="discrete" initial="calculated" description="Desired cable direction: n_d = F_xd/|F_xd| under the UDE laws, -q_c under the geometric law, component 3">
      <Real/>
    </ScalarVariable>
    <!-- index 52 --><ScalarVariable name="diagnostics.t_x" valueReference="51" causality="output" variability="discrete" initial="calculated" description="Cable tension the law asks: T_x = n'F_xd, eq (10), under the UDE laws; -A'q under the geometric law">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 53 --><ScalarVariable name="diagnostics.max_feasibility_p" valueReference="52" causality="output" variability="discrete" initial="calculated" description="Largest P(t) of Definition 1 over the reference so far (believed parameters; must stay &lt; 1)">
      <Real/>
    </ScalarVariable>
    <!-- index 54 --><ScalarVariable name="estimate.m_l" valueReference="53" causality="output" variability="discrete" initial="calculated" description="Load mass the law used: estimated online with options.load_mass = estimated (docs/control-law.md section 10), else the told model.m_l">
      <Real unit="kg"/>
    </ScalarVariable>
    <!-- index 55 --><ScalarVariable name="estimate.ell" valueReference="54" causality="output" variability="discrete" initial="calculated" description="Cable length the law used: measured from the positions with options.cable_length = measured (docs/control-law.md section 9), else the told model.ell">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 56 --><ScalarVariable name="estimate.ell_measured" valueReference="55" causality="output" variability="discrete" initial="calculated" description="1 when estimate.ell is the measured cable length, 0 when it is the told one">
      <Real/>
    </ScalarVariable>
    <!-- index 57 --><ScalarVariable name="diagnostics.samples" valueReference="56" causality="output" variability="discrete" initial="calculated" description="Control updates performed">
      <Integer/>
    </ScalarVariable>
    <!-- index 58 --><ScalarVariable name="diagnostics.held_samples" valueReference="57" causality="output" variability="discrete" initial="calculated" description="Control samples that held the previous command because the inputs were not a measurement (control.invalid_input = hold)">
      <Integer/>
    </ScalarVariable>
    <!-- index 59 --><ScalarVariable name="model.m_q" valueReference="58" causality="parameter" variability="fixed" initial="exact" description="Quadrotor mass m_Q the controller believes">
      <Real unit="kg" start="0.21" min="0.0" max="1000.0"/>
    </ScalarVariable>
    <!-- index 60 --><ScalarVariable name="model.m_l" valueReference="59" causality="parameter" variability="fixed" initial="exact" description="Load mass m_L the controller believes">
      <Real unit="kg" start="0.05" min="0.0" max="1000.0"/>
    </ScalarVariable>
    <!-- index 61 --><ScalarVariable name="model.ell" valueReference="60" causality="parameter" variability="fixed" initial="exact" description="Cable length l the controller believes">
      <Real unit="m" start="0.6" min="0.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 62 --><ScalarVariable name="model.g" valueReference="61" causality="parameter" variability="fixed" initial="exact" description="Gravitational acceleration g (along +e3, down) the controller believes">
      <Real unit="m/s2" start="9.81" min="0.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 63 --><ScalarVariable name="gains.k_p" valueReference="62" causality="parameter" variability="tunable" initial="exact" description="Position gain k_p in e = k_p e_p + e_v">
      <Real unit="1/s" start="1.0" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <!-- index 64 --><ScalarVariable name="gains.k_2" valueReference="63" causality="parameter" variability="tunable" initial="exact" description="Coupling error gain k_2, eq (13)">
      <Real unit="1/s" start="1.0" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <!-- index 65 --><ScalarVariable name="gains.k_n" valueReference="64" causality="parameter" variability="tunable" initial="exact" description="Cable direction gain k_n">
      <Real unit="1/s" start="2.0" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <!-- index 66 --><ScalarVariable name="gains.k_omega" valueReference="65" causality="parameter" variability="tunable" initial="exact" description="Cable rate gain k_omega">
      <Real unit="1/s" start="2.0" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <!-- index 67 --><ScalarVariable name="gains.k_psi" valueReference="66" causality="parameter" variability="tunable" initial="exact" description="Yaw gain k_psi, eq (21)">
      <Real unit="1/s" start="2.0" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <!-- index 68 --><ScalarVariable name="gains.k_omega_q" valueReference="67" causality="parameter" variability="tunable" initial="exact" description="Thrust direction gain k_omegaQ, eq (21)">
      <Real unit="1/s" start="4.0" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <!-- index 69 --><ScalarVariable name="gains.k_l" valueReference="68" causality="parameter" variability="tunable" initial="exact" description="Load UDE bandwidth k_L, eq (14) (0 turns it off)">
      <Real unit="1/s" start="10.0" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <!-- index 70 --><ScalarVariable name="gains.k_c" valueReference="69" causality="parameter" variability="tunable" initial="exact" description="Cable UDE bandwidth k_C (0 turns it off)">
      <Real unit="1/s" start="10.0" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <!-- index 71 --><ScalarVariable name="gains.k_x" valueReference="70" causality="parameter" variability="tunable" initial="exact" description="Bandwidth k_X of the filter for the disturbance-aware model's load constant c_L (docs/control-law.md)">
      <Real unit="1/s" start="10.0" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <!-- index 72 --><ScalarVariable name="gains.k_y" valueReference="71" causality="parameter" variability="tunable" initial="exact" description="Bandwidth k_Y of the filter for the disturbance-aware model's cable constant c_C (docs/control-law.md)">
      <Real unit="1/s" start="10.0" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <!-- index 73 --><ScalarVariable name="reference.yaw" valueReference="72" causality="parameter" variability="tunable" initial="exact" description="Desired yaw psi_d">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 74 --><ScalarVariable name="control.period" valueReference="73" causality="parameter" variability="fixed" initial="exact" description="Control period: the law is sampled on the grid startTime + k*period inside each doStep">
      <Real unit="s" start="0.001" min="1e-6" max="1000.0"/>
    </ScalarVariable>
    <!-- index 75 --><ScalarVariable name="control.invalid_input" valueReference="74" causality="parameter" variability="fixed" initial="exact" description="What a sample does with inputs that are no measurement (a zero quaternion, the load at the quadrotor): 0 error, 1 hold">
      <Enumeration declaredType="InvalidInput" start="0"/>
    </ScalarVariable>
    <!-- index 76 --><ScalarVariable name="reference.source" valueReference="75" causality="parameter" variability="fixed" initial="exact" description="Where the load reference comes from: 0 builtin, 1 inputs">
      <Enumeration declaredType="ReferenceSource" start="0"/>
    </ScalarVariable>
    <!-- index 77 --><ScalarVariable name="trajectory.kind" valueReference="76" causality="parameter" variability="fixed" initial="exact" description="Built-in trajectory: 0 hover, 1 line, 2 lissajous, 3 figure-eight">
      <Enumeration declaredType="TrajectoryKind" start="2"/>
    </ScalarVariable>
    <!-- index 78 --><ScalarVariable name="trajectory.speed" valueReference="77" causality="parameter" variability="fixed" initial="exact" description="Speed v_d along the Lissajous or Sec. VII-B4 curve">
      <Real unit="m/s" start="0.5" min="0.0"/>
    </ScalarVariable>
    <!-- index 79 --><ScalarVariable name="trajectory.offset[1]" valueReference="78" causality="parameter" variability="fixed" initial="exact" description="Trajectory offset (hover point, line start), inertial frame, e3 down, component 1">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 80 --><ScalarVariable name="trajectory.offset[2]" valueReference="79" causality="parameter" variability="fixed" initial="exact" description="Trajectory offset (hover point, line start), inertial frame, e3 down, component 2">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 81 --><ScalarVariable name="trajectory.offset[3]" valueReference="80" causality="parameter" variability="fixed" initial="exact" description="Trajectory offset (hover point, line start), inertial frame, e3 down, component 3">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 82 --><ScalarVariable name="trajectory.velocity[1]" valueReference="81" causality="parameter" variability="fixed" initial="exact" description="Line velocity, inertial frame, e3 down, component 1">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 83 --><ScalarVariable name="trajectory.velocity[2]" valueReference="82" causality="parameter" variability="fixed" initial="exact" description="Line velocity, inertial frame, e3 down, component 2">
      <Real unit="m/s" start="1.0"/>
    </ScalarVariable>
    <!-- index 84 --><ScalarVariable name="trajectory.velocity[3]" valueReference="83" causality="parameter" variability="fixed" initial="exact" description="Line velocity, inertial frame, e3 down, component 3">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 85 --><ScalarVariable name="options.derivatives" valueReference="84" causality="parameter" variability="fixed" initial="exact" description="Along which model the ude law differentiates its signals: 0 disturbance-aware, 1 paper-nominal, 2 numerical, 3 disturbance-free">
      <Enumeration declaredType="DerivativeModel" start="0"/>
    </ScalarVariable>
    <!-- index 86 --><ScalarVariable name="options.numdiff_cutoff_hz" valueReference="85" causality="parameter" variability="fixed" initial="exact" description="Cut-off of the first-order low-pass on each numerical derivative (options.derivatives = numerical)">
      <Real unit="Hz" start="5.0" min="0.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 87 --><ScalarVariable name="options.actuator_lag_s" valueReference="86" causality="parameter" variability="fixed" initial="exact" description="Declared first-order lag of the motors (the gain schedule and the load-mass estimate use it)">
      <Real unit="s" start="0.0" min="0.0" max="10.0"/>
    </ScalarVariable>
    <!-- index 88 --><ScalarVariable name="options.velocity_cutoff_hz" valueReference="87" causality="parameter" variability="fixed" initial="exact" description="Declared cut-off of the first-order low-pass the measured velocities come through (0: true velocities)">
      <Real unit="Hz" start="0.0" min="0.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 89 --><ScalarVariable name="options.rate_loop_gain_x" valueReference="88" causality="parameter" variability="fixed" initial="exact" description="Declared body-rate loop gain about body x (0: body rates as commanded; the attitude prediction uses it)">
      <Real unit="1/s" start="0.0" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <!-- index 90 --><ScalarVariable name="options.rate_loop_gain_y" valueReference="89" causality="parameter" variability="fixed" initial="exact" description="Declared body-rate loop gain about body y (0: body rates as commanded)">
      <Real unit="1/s" start="0.0" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <!-- index 91 --><ScalarVariable name="options.rate_loop_gain_z" valueReference="90" causality="parameter" variability="fixed" initial="exact" description="Declared body-rate loop gain about body z (0: body rates as commanded)">
      <Real unit="1/s" start="0.0" min="0.0" max="10000.0"/>
    </ScalarVariable>
    <!-- index 92 --><ScalarVariable name="options.measurement_latency_s" valueReference="91" causality="parameter" variability="fixed" initial="exact" description="Declared end-to-end latency of the measurements and the command link (the gain schedule counts it)">
      <Real unit="s" start="0.0" min="0.0" max="10.0"/>
    </ScalarVariable>
    <!-- index 93 --><ScalarVariable name="options.delay_reserve_s" valueReference="92" causality="parameter" variability="fixed" initial="exact" description="Unmodelled delay the gain schedule keeps margin for">
      <Real unit="s" start="0.0" min="0.0" max="10.0"/>
    </ScalarVariable>
    <!-- index 94 --><ScalarVariable name="options.velocity_jump_m" valueReference="93" causality="parameter" variability="fixed" initial="exact" description="The velocity observer's jump threshold: an innovation whose distance over a sample is beyond it is taken in faster, beyond twice it whole (0: always at the filter's rate)">
      <Real unit="m" start="0.003" min="0.0" max="10.0"/>
    </ScalarVariable>
    <!-- index 95 --><ScalarVariable name="options.velocity_observer_hz" valueReference="94" causality="parameter" variability="fixed" initial="exact" description="The velocity observer's own cut-off (0: the declared filter's, which makes it the measured velocity plus the filter's lag)">
      <Real unit="Hz" start="10.0" min="0.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 96 --><ScalarVariable name="options.gain_schedule" valueReference="95" causality="parameter" variability="fixed" initial="exact" description="How the ude law's inner gains follow the declared control period and actuator lag: 0 actuation-delay, 1 fixed">
      <Enumeration declaredType="GainSchedule" start="0"/>
    </ScalarVariable>
    <!-- index 97 --><ScalarVariable name="options.cable_length" valueReference="96" causality="parameter" variability="fixed" initial="exact" description="Which cable length the ude law uses: 0 measured, 1 told">
      <Enumeration declaredType="CableLengthSource" start="0"/>
    </ScalarVariable>
    <!-- index 98 --><ScalarVariable name="options.load_mass" valueReference="97" causality="parameter" variability="fixed" initial="exact" description="Which load mass the ude law uses: 0 estimated, 1 told, 2 estimated-no-handover">
      <Enumeration declaredType="LoadMassSource" start="0"/>
    </ScalarVariable>
    <!-- index 99 --><ScalarVariable name="options.attitude_prediction" valueReference="98" causality="parameter" variability="fixed" initial="exact" description="Which attitude the ude law sees: the measured one, or the one its held body-rate commands will reach through the declared rate loop and motors: 0 rate-loop, 1 off">
      <Enumeration declaredType="AttitudePrediction" start="0"/>
    </ScalarVariable>
    <!-- index 100 --><ScalarVariable name="options.velocity_estimate" valueReference="99" causality="parameter" variability="fixed" initial="exact" description="Which velocities the ude law uses under a declared velocity filter (options.velocity_cutoff_hz): the measured ones, or its own observer's, without the filter's lag: 0 observer, 1 measured, 2 observer-jumps-in-udes">
      <Enumeration declaredType="VelocityEstimate" start="0"/>
    </ScalarVariable>
    <!-- index 101 --><ScalarVariable name="options.cable_feedforward" valueReference="100" causality="parameter" variability="fixed" initial="exact" description="Coefficient of n_d in W: 0 unit, 1 k-n">
      <Enumeration declaredType="CableFeedforward" start="0"/>
    </ScalarVariable>
    <!-- index 102 --><ScalarVariable name="controller.law" valueReference="101" causality="parameter" variability="fixed" initial="exact" description="The control law: 0 ude, 1 ude-disturbance-free, 2 nominal, 3 ude-numdiff, 4 ude-paper, 5 geometric">
      <Enumeration declaredType="LawKind" start="0"/>
    </ScalarVariable>
    <!-- index 103 --><ScalarVariable name="geometric.k_x" valueReference="102" causality="parameter" variability="tunable" initial="exact" description="Geometric baseline: load position gain k_x">
      <Real unit="N/m" start="0.52" min="0.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 104 --><ScalarVariable name="geometric.k_v" valueReference="103" causality="parameter" variability="tunable" initial="exact" description="Geometric baseline: load velocity gain k_v">
      <Real unit="N.s/m" start="0.52" min="0.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 105 --><ScalarVariable name="geometric.k_q" valueReference="104" causality="parameter" variability="tunable" initial="exact" description="Geometric baseline: cable direction gain k_q">
      <Real unit="N" start="8.064" min="0.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 106 --><ScalarVariable name="geometric.k_omega" valueReference="105" causality="parameter" variability="tunable" initial="exact" description="Geometric baseline: cable rate gain k_omega">
      <Real unit="N.s" start="2.016" min="0.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 107 --><ScalarVariable name="geometric.k_r" valueReference="106" causality="parameter" variability="tunable" initial="exact" description="Geometric baseline: attitude gain k_R of the body-rate command">
      <Real unit="1/s" start="10.0" min="0.0" max="1000000.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="35" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="36" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="37" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="38" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="39" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="40" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="41" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="42" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="43" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="44" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="45" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="46" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="47" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="48" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="49" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="50" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="51" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="52" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="53" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="54" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="55" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="56" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="57" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="58" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="35" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="36" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="37" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="38" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="39" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="40" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="41" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="42" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="43" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="44" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="45" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="46" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="47" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="48" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="49" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="50" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="51" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="52" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="53" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="54" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="55" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="56" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="57" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
      <Unknown index="58" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
