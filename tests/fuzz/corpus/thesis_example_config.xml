 <rayman>
<system name="Rayman Engine">

<resolution width="400" height="300" bitsperpixel="0" fullscreen="0"/>
<path basedir="." data="data/" scene="scene/" object="ray"/>
<scene name="thesis_example.xml"/>
<misc screenshot="1" waitforescape="1" doloop="0" blackandwhite="0"/>

</system>

<raytracer>
<sampling type="1" size="4" numbers="3" />
<shading use="1"/>
<shadow use="1" caching="1" skipnext="0"/>
<light rangechecking="0"/>
<viewfrustumculling use="0"/>
<reflection depth="1"/>
<projectionextents value="1" show="0"/>

</raytracer>
</rayman>
