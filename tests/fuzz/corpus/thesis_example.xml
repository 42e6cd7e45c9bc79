<scene>
<camera>

<eye x="0" y="130" z="-300"/>
<target x="0" y="0" z="0"/>
<up x="0" y="1" z="1"/>
<plane near="1.0" far="2000.0"/>
<fov value="60.0"/>

</camera>
<light>

<position x="0" y="200" z="-200"/>
<ambient r="0.0" g="0.0" b="0.0"/>
<diffuse r="0.3" g="0.3" b="0.3"/>
<specular r="0.8" g="0.8" b="0.8"/>
<attenuation constant="1" linear="0" quadric="0"/>
<range value="1000" />

</light>
<plane>

<position x="0" y="-10" z="0"/>
<normal a="0" b="1" c="0"/>
<material name="gold"/>

</plane>
</scene>
