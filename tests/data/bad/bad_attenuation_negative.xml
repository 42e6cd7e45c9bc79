<scene>
  <camera>
    <eye x="0" y="0" z="-10"/> <target x="0" y="0" z="0"/>
  </camera>
  <light>
    <position x="0" y="10" z="0"/>
    <attenuation constant="1" linear="-0.1" quadric="0"/>
  </light>
</scene>
