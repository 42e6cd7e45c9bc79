<rayman>
  <system>
    <resolution width="0" height="240"/>
  </system>
</rayman>
